// SpscQueue across two threads: a million items arrive in order, none lost or
// duplicated, and each slot's contents arrive whole. Also built under ThreadSanitizer
// (test_spsc_tsan), which checks the acquire/release pairing.
#include <catch2/catch.hpp>

#include <cstdint>
#include <thread>

#include "suspd/realtime/spsc_queue.hpp"

namespace {
// More than one word, so a slot published before it was fully written would show as
// a mismatch between the fields.
struct Item {
    std::uint64_t seq = 0;
    std::uint64_t inv = 0;  // ~seq
    std::uint64_t sq = 0;   // seq * seq (mod 2^64)
};
}  // namespace

TEST_CASE("SpscQueue moves a million items between two threads in order", "[spsc][threads]") {
    constexpr std::uint64_t kN = 1'000'000;
    suspd::daemon::SpscQueue<Item> q(1024);
    std::thread producer([&] {
        for (std::uint64_t i = 1; i <= kN;) {
            if (q.try_push(Item{i, ~i, i * i}))
                ++i;
            else
                std::this_thread::yield();
        }
    });
    std::uint64_t expected = 1, bad = 0, sum = 0;
    Item it;
    while (expected <= kN) {
        if (!q.try_pop(it)) {
            std::this_thread::yield();
            continue;
        }
        if (it.seq != expected || it.inv != ~it.seq || it.sq != it.seq * it.seq) ++bad;
        sum += it.seq;
        expected = it.seq + 1;  // resynchronise so one fault is counted once
    }
    producer.join();
    REQUIRE(bad == 0);
    REQUIRE(expected == kN + 1);
    REQUIRE(sum == kN * (kN + 1) / 2);  // 1 + ... + N: nothing lost, nothing twice
    REQUIRE_FALSE(q.try_pop(it));       // and nothing extra
}
