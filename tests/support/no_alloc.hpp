// Whole-heap allocation counter for tests of real-time code.
//
// malloc, calloc, realloc, aligned_alloc, posix_memalign and free are interposed
// for the whole process (so Eigen, libstdc++ and every library are covered, not
// only operator new). Wrap the code under test in a NoAllocScope and check
// allocations() afterwards:
//
//   suspd::test::NoAllocScope guard;
//   for (...) tick();
//   REQUIRE(guard.allocations() == 0);
//
// Under ASan/TSan the sanitizer owns malloc; there the counter uses the sanitizer's
// own allocation hooks, which see every allocation just the same.
#pragma once
#include <cstddef>

namespace suspd::test {

bool hook_covers_malloc() noexcept;

class NoAllocScope {
public:
    NoAllocScope() noexcept;
    ~NoAllocScope();
    NoAllocScope(const NoAllocScope&) = delete;
    NoAllocScope& operator=(const NoAllocScope&) = delete;
    // Allocations (malloc-family calls and operator new) on any thread since construction.
    std::size_t allocations() const noexcept;
    std::size_t frees() const noexcept;

private:
    std::size_t start_allocs_;
    std::size_t start_frees_;
};

}  // namespace suspd::test
