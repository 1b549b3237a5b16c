// Absolute-deadline loop timing with a skip-on-overrun policy.
#include "suspd/realtime/loop_timer.hpp"

#include <cerrno>
#include <ctime>
#include <limits>

namespace suspd::daemon {

std::int64_t MonotonicClock::now_ns() noexcept {
    timespec ts{};
    ::clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void MonotonicClock::sleep_until(std::int64_t t_ns) noexcept {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000);
    ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000);
    // A signal interrupts the sleep with EINTR; the deadline is absolute, so just sleep again.
    while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
}

LoopTimer::LoopTimer(Clock& clock, std::int64_t period_ns) noexcept
    : clock_(clock), period_(period_ns > 0 ? period_ns : 1) {}

void LoopTimer::start_at(std::int64_t t0_ns) noexcept {
    t0_ = t0_ns;
    next_slot_ = 0;
    ticks_ = overrun_ticks_ = missed_slots_ = 0;
    consecutive_ = 0;
}

void LoopTimer::start() noexcept { start_at(clock_.now_ns() + period_); }

TickTiming LoopTimer::wait_next() noexcept {
    const std::int64_t before = clock_.now_ns();
    std::uint64_t missed = 0;
    const std::int64_t late = before - next_deadline_ns();
    if (late > 0) {
        // Late for slot n by `late`: the slots n .. n+m-1 with deadlines before now are gone,
        // m = ceil(late / P). Skip them and wait for slot n+m, the first whose deadline is
        // not behind us (it may be exactly now: that one is on time). Never burst to catch up.
        missed = static_cast<std::uint64_t>((late + period_ - 1) / period_);
        next_slot_ += missed;
    }
    TickTiming t;
    t.slot = next_slot_;
    t.deadline_ns = next_deadline_ns();
    clock_.sleep_until(t.deadline_ns);
    t.latency_ns = clock_.now_ns() - t.deadline_ns;
    t.missed = missed > std::numeric_limits<std::uint32_t>::max() ? std::numeric_limits<std::uint32_t>::max()
                                                                    : static_cast<std::uint32_t>(missed);
    ++next_slot_;
    ++ticks_;
    if (missed > 0) {
        ++overrun_ticks_;
        missed_slots_ += missed;
        if (consecutive_ < std::numeric_limits<std::uint32_t>::max()) ++consecutive_;
    } else {
        consecutive_ = 0;
    }
    return t;
}

}  // namespace suspd::daemon
