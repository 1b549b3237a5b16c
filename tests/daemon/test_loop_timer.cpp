// LoopTimer with a fake clock: deadlines on the grid, latency, skip-on-overrun.
#include <catch2/catch.hpp>

#include <algorithm>

#include "no_alloc.hpp"
#include "suspd/realtime/loop_timer.hpp"

using suspd::daemon::Clock;
using suspd::daemon::LoopTimer;
using suspd::daemon::MonotonicClock;
using suspd::daemon::TickTiming;

namespace {
// Time moves only when told to: work() advances it, sleep_until jumps to the target
// (plus a configurable wake-up delay, as a kernel would add).
struct FakeClock final : Clock {
    std::int64_t now = 0;
    std::int64_t wake_delay = 0;
    int sleeps = 0;
    std::int64_t now_ns() noexcept override { return now; }
    void sleep_until(std::int64_t t) noexcept override {
        ++sleeps;
        now = std::max(now, t) + wake_delay;
    }
    void work(std::int64_t ns) { now += ns; }
};
constexpr std::int64_t kP = 1'000'000;  // 1 kHz
}  // namespace

TEST_CASE("on-time ticks sit on the grid with zero latency", "[loop_timer]") {
    FakeClock c;
    LoopTimer t(c, kP);
    t.start_at(5 * kP);
    for (std::uint64_t k = 0; k < 5; ++k) {
        c.work(kP / 4);  // a quarter period of work: well within budget
        const TickTiming w = t.wait_next();
        REQUIRE(w.slot == k);
        REQUIRE(w.deadline_ns == 5 * kP + static_cast<std::int64_t>(k) * kP);
        REQUIRE(w.latency_ns == 0);
        REQUIRE(w.missed == 0);
        REQUIRE(t.consecutive_overruns() == 0);
    }
    REQUIRE(t.ticks() == 5);
    REQUIRE(t.missed_slots() == 0);
}

TEST_CASE("wake-up latency is now minus the deadline", "[loop_timer]") {
    FakeClock c;
    c.wake_delay = 30'000;  // the kernel wakes us 30 us late
    LoopTimer t(c, kP);
    t.start();  // first deadline one period after now (0)
    const TickTiming a = t.wait_next();
    REQUIRE(a.deadline_ns == kP);
    REQUIRE(a.latency_ns == 30'000);
    // The next deadline stays on the grid: lateness does not shift it.
    const TickTiming b = t.wait_next();
    REQUIRE(b.deadline_ns == 2 * kP);
    REQUIRE(b.latency_ns == 30'000);
    REQUIRE(b.missed == 0);
}

TEST_CASE("an overrun of 2.5 periods skips 2 slots and resumes on the grid", "[loop_timer]") {
    FakeClock c;
    LoopTimer t(c, kP);
    t.start_at(kP);
    const TickTiming first = t.wait_next();  // slot 0 at 1 ms, now = 1 ms
    REQUIRE(first.slot == 0);
    // The tick's work takes 2.5 P: now = 3.5 ms. Slots 1 (2 ms) and 2 (3 ms) have passed;
    // slot 3 (4 ms) is the first ahead. Missed = ceil((3.5 - 2) / 1) = 2.
    c.work(5 * kP / 2);
    const TickTiming late = t.wait_next();
    REQUIRE(late.missed == 2);
    REQUIRE(late.slot == 3);
    REQUIRE(late.deadline_ns == 4 * kP);  // aligned to t0 + k P, not to when the work ended
    REQUIRE(late.latency_ns == 0);        // slept the remaining 0.5 P to the deadline
    REQUIRE(c.now == 4 * kP);
    REQUIRE(t.consecutive_overruns() == 1);
    REQUIRE(t.missed_slots() == 2);
    REQUIRE(t.overrun_ticks() == 1);
    // The next tick is on time again: the consecutive count resets, totals stay.
    const TickTiming next = t.wait_next();
    REQUIRE(next.slot == 4);
    REQUIRE(next.missed == 0);
    REQUIRE(t.consecutive_overruns() == 0);
    REQUIRE(t.missed_slots() == 2);
}

TEST_CASE("consecutive overruns count up and reset on an on-time tick", "[loop_timer]") {
    FakeClock c;
    LoopTimer t(c, kP);
    t.start_at(0);
    (void)t.wait_next();  // slot 0 at 0
    // Work of 1.5 P per tick: each wait finds the next slot 0.5 P behind -> skips 1.
    for (std::uint32_t n = 1; n <= 3; ++n) {
        c.work(3 * kP / 2);
        const TickTiming w = t.wait_next();
        REQUIRE(w.missed == 1);
        REQUIRE(t.consecutive_overruns() == n);
        REQUIRE(w.deadline_ns % kP == 0);  // always on the grid
    }
    REQUIRE(t.missed_slots() == 3);
    c.work(kP / 2);
    REQUIRE(t.wait_next().missed == 0);
    REQUIRE(t.consecutive_overruns() == 0);
}

TEST_CASE("finishing exactly on the next deadline is on time", "[loop_timer]") {
    FakeClock c;
    LoopTimer t(c, kP);
    t.start_at(0);
    (void)t.wait_next();  // slot 0
    c.work(kP);           // now == deadline of slot 1
    const TickTiming a = t.wait_next();
    REQUIRE(a.missed == 0);
    REQUIRE(a.slot == 1);
    REQUIRE(a.latency_ns == 0);
    c.work(2 * kP);  // now == deadline of slot 3: slot 2 is gone, slot 3 runs on time
    const TickTiming b = t.wait_next();
    REQUIRE(b.missed == 1);
    REQUIRE(b.slot == 3);
    REQUIRE(b.latency_ns == 0);
}

TEST_CASE("timer bookkeeping allocates nothing", "[loop_timer][noalloc]") {
    FakeClock c;
    LoopTimer t(c, kP);
    t.start_at(0);
    suspd::test::NoAllocScope guard;
    for (int i = 0; i < 10000; ++i) {
        c.work(i % 7 == 0 ? 2 * kP + 1 : kP / 3);  // a mix of overruns and on-time ticks
        (void)t.wait_next();
    }
    REQUIRE(guard.allocations() == 0);
    REQUIRE(t.ticks() == 10000);
}

TEST_CASE("MonotonicClock sleeps until an absolute deadline", "[loop_timer]") {
    MonotonicClock c;
    const std::int64_t a = c.now_ns();
    c.sleep_until(a - 1000);  // a deadline in the past returns at once
    const std::int64_t target = c.now_ns() + 200'000;
    c.sleep_until(target);
    REQUIRE(c.now_ns() >= target);  // never early (a property, not a duration)
    REQUIRE(c.now_ns() >= a);
}
