// Bounded lock-free single-producer / single-consumer ring.
//
// The real-time loop is the one producer, the recorder's writer thread the one
// consumer. The ring is allocated once at construction; push and pop touch only
// that storage and two atomics, so both ends are wait-free and allocation-free.
#pragma once
#include <atomic>
#include <cstddef>
#include <memory>
#include <type_traits>

namespace suspd::daemon {

// One cache line on x86-64 (std::hardware_destructive_interference_size makes
// GCC warn that its value is ABI-unstable, so the constant is spelled out).
inline constexpr std::size_t kCacheLine = 64;

template <class T>
class SpscQueue {
    static_assert(std::is_trivially_copyable_v<T>, "the ring copies elements as plain bytes");
    static_assert(std::is_default_constructible_v<T>, "the ring is value-initialised up front");

public:
    // Capacity is rounded up to a power of two (at least 1) so that an index
    // maps to a slot by a mask. Allocates and value-initialises (prefaults) the ring.
    // \note This method is not real-time safe (it allocates).
    explicit SpscQueue(std::size_t min_capacity)
        : capacity_(round_up_pow2(min_capacity)),
          mask_(capacity_ - 1),
          slots_(std::make_unique<T[]>(capacity_)) {}

    SpscQueue(const SpscQueue&) = delete;
    SpscQueue& operator=(const SpscQueue&) = delete;

    // Producer side. False when the ring is full (nothing is written; the caller counts the drop).
    // \note Real-time: wait-free, no allocation, no lock. Call from the single producer thread only.
    bool try_push(const T& value) noexcept {
        const std::size_t tail = prod_.tail.load(std::memory_order_relaxed);
        if (tail - prod_.head_cache == capacity_) {
            // Looks full with the stale view: refresh it (acquire pairs with the consumer's
            // release, so the slot it vacated is really free before we overwrite it).
            prod_.head_cache = cons_.head.load(std::memory_order_acquire);
            if (tail - prod_.head_cache == capacity_) return false;
        }
        slots_[tail & mask_] = value;
        // Release publishes the slot's contents before the consumer can see the new tail.
        prod_.tail.store(tail + 1, std::memory_order_release);
        return true;
    }

    // Consumer side. False when the ring is empty (out is left untouched).
    // \note Real-time: wait-free, no allocation, no lock. Call from the single consumer thread only.
    bool try_pop(T& out) noexcept {
        const std::size_t head = cons_.head.load(std::memory_order_relaxed);
        if (head == cons_.tail_cache) {
            cons_.tail_cache = prod_.tail.load(std::memory_order_acquire);
            if (head == cons_.tail_cache) return false;
        }
        out = slots_[head & mask_];
        // Release: our read of the slot happens before the producer may reuse it.
        cons_.head.store(head + 1, std::memory_order_release);
        return true;
    }

    // Number of queued elements as seen at some instant during the call; exact only
    // when neither end is moving. Safe from either end or a third thread.
    // \note Real-time: no allocation, no lock.
    std::size_t size_approx() const noexcept {
        // Head first: tail only grows, so the later tail load is never behind this head.
        const std::size_t head = cons_.head.load(std::memory_order_acquire);
        const std::size_t tail = prod_.tail.load(std::memory_order_acquire);
        const std::size_t n = tail - head;
        return n > capacity_ ? capacity_ : n;
    }

    bool empty_approx() const noexcept { return size_approx() == 0; }
    std::size_t capacity() const noexcept { return capacity_; }

private:
    static std::size_t round_up_pow2(std::size_t n) noexcept {
        std::size_t c = 1;
        while (c < n) c <<= 1;
        return c;
    }

    // Indices count up without wrapping to the ring size (a 64-bit count outlives the
    // bench); with a power-of-two capacity, tail - head stays exact across the 2^64 wrap.
    // Each end's written index and its private cached copy of the other end's index
    // share one line; the two ends never write the same line.
    struct alignas(kCacheLine) ProducerSide {
        std::atomic<std::size_t> tail{0};
        std::size_t head_cache = 0;  // producer's last view of cons_.head
    };
    struct alignas(kCacheLine) ConsumerSide {
        std::atomic<std::size_t> head{0};
        std::size_t tail_cache = 0;  // consumer's last view of prod_.tail
    };
    static_assert(std::atomic<std::size_t>::is_always_lock_free);

    ProducerSide prod_;
    ConsumerSide cons_;
    // Read-only after construction: its own line, so neither end's writes evict it.
    alignas(kCacheLine) const std::size_t capacity_;
    const std::size_t mask_;
    const std::unique_ptr<T[]> slots_;
};

}  // namespace suspd::daemon
