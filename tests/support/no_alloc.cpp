#include "no_alloc.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<std::size_t> g_allocs{0};
std::atomic<std::size_t> g_frees{0};
std::atomic<int> g_armed{0};

inline void count_alloc() noexcept {
    if (g_armed.load(std::memory_order_relaxed) > 0) g_allocs.fetch_add(1, std::memory_order_relaxed);
}
inline void count_free() noexcept {
    if (g_armed.load(std::memory_order_relaxed) > 0) g_frees.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SUSPD_HOOK_MALLOC 0
#else
#define SUSPD_HOOK_MALLOC 1
#endif

#if SUSPD_HOOK_MALLOC
// glibc exports its allocator under these names; interposing the public ones
// catches every allocation in the process, whoever makes it.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
    count_alloc();
    return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
    count_alloc();
    return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) {
    count_alloc();
    return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
    count_alloc();
    return __libc_memalign(a, n);
}
void* memalign(std::size_t a, std::size_t n) {
    count_alloc();
    return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
    count_alloc();
    void* p = __libc_memalign(a, n);
    if (p == nullptr) return 12;  // ENOMEM
    *out = p;
    return 0;
}
void free(void* p) {
    if (p != nullptr) count_free();
    __libc_free(p);
}
}
#else
// Sanitizer builds: the sanitizer owns malloc, and offers hooks on every allocation
// it serves (malloc family and operator new alike).
// Declared here: GCC ships the runtime symbol but not allocator_interface.h.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void on_malloc(const volatile void*, std::size_t) { count_alloc(); }
void on_free(const volatile void* p) {
    if (p != nullptr) count_free();
}
const int g_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}  // namespace
#endif

namespace suspd::test {

bool hook_covers_malloc() noexcept {
#if SUSPD_HOOK_MALLOC
    return true;
#else
    return g_installed != 0;
#endif
}

NoAllocScope::NoAllocScope() noexcept
    : start_allocs_(g_allocs.load()), start_frees_(g_frees.load()) {
    g_armed.fetch_add(1);
}
NoAllocScope::~NoAllocScope() { g_armed.fetch_sub(1); }
std::size_t NoAllocScope::allocations() const noexcept { return g_allocs.load() - start_allocs_; }
std::size_t NoAllocScope::frees() const noexcept { return g_frees.load() - start_frees_; }

}  // namespace suspd::test
