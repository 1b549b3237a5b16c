// SpscQueue on one thread: capacity, empty, full, wrap-around, no allocation.
#include <catch2/catch.hpp>

#include "no_alloc.hpp"
#include "suspd/realtime/spsc_queue.hpp"
#include "suspd/realtime/tick_record.hpp"

using suspd::daemon::SpscQueue;
using suspd::daemon::TickRecord;

TEST_CASE("SpscQueue rounds its capacity up to a power of two", "[spsc]") {
    CHECK(SpscQueue<int>(0).capacity() == 1);
    CHECK(SpscQueue<int>(1).capacity() == 1);
    CHECK(SpscQueue<int>(5).capacity() == 8);
    CHECK(SpscQueue<int>(8).capacity() == 8);
    CHECK(SpscQueue<int>(1000).capacity() == 1024);
}

TEST_CASE("SpscQueue: pop on empty fails, push on full fails, order is FIFO", "[spsc]") {
    SpscQueue<int> q(4);
    int v = -1;
    REQUIRE_FALSE(q.try_pop(v));
    REQUIRE(v == -1);  // untouched on failure
    REQUIRE(q.size_approx() == 0);
    for (int i = 0; i < 4; ++i) REQUIRE(q.try_push(10 + i));
    REQUIRE(q.size_approx() == 4);
    REQUIRE_FALSE(q.try_push(99));  // all 4 slots used: full
    REQUIRE(q.size_approx() == 4);
    for (int i = 0; i < 4; ++i) {
        REQUIRE(q.try_pop(v));
        REQUIRE(v == 10 + i);
    }
    REQUIRE_FALSE(q.try_pop(v));
    REQUIRE(q.size_approx() == 0);
    // After one pop, exactly one push fits again.
    REQUIRE(q.try_push(1));
    REQUIRE(q.try_push(2));
    REQUIRE(q.try_pop(v));
    REQUIRE(q.try_push(3));
}

TEST_CASE("SpscQueue wraps around the ring many times", "[spsc]") {
    // Capacity 4, 3 items per round, 100 rounds: 300 items, the indices cross the ring
    // boundary 75 times; each round also fills to full from a shifted head.
    SpscQueue<int> q(4);
    int next_in = 0, next_out = 0, v = 0;
    for (int round = 0; round < 100; ++round) {
        for (int k = 0; k < 3; ++k) REQUIRE(q.try_push(next_in++));
        REQUIRE(q.try_push(next_in++));  // the fourth fills the ring wherever the head is
        REQUIRE_FALSE(q.try_push(-1));
        for (int k = 0; k < 4; ++k) {
            REQUIRE(q.try_pop(v));
            REQUIRE(v == next_out++);
        }
        REQUIRE_FALSE(q.try_pop(v));
    }
    REQUIRE(next_out == 400);
}

TEST_CASE("SpscQueue push and pop do not allocate", "[spsc][noalloc]") {
    SpscQueue<TickRecord> q(64);
    TickRecord r, out;
    std::uint64_t sum = 0;
    suspd::test::NoAllocScope guard;
    for (std::uint64_t i = 0; i < 10000; ++i) {
        r.tick = i;
        (void)q.try_push(r);
        if (q.try_pop(out)) sum += out.tick;
        (void)q.size_approx();
    }
    REQUIRE(guard.allocations() == 0);
    REQUIRE(sum == 10000ull * 9999ull / 2);  // every tick pushed came back: sum 0..9999
}
