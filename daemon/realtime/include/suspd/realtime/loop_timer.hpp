// The loop's sleep and overrun policy, with the clock injected so tests need not sleep.
//
// Deadlines sit on a fixed grid t0 + k * period (absolute, so jitter never accumulates).
// wait_next() sleeps until the next slot's deadline and reports the wake-up latency
// (now - deadline). If the previous tick's work ran past one or more deadlines, those
// slots are skipped — never run back to back to catch up — and counted as missed.
#pragma once
#include <cstdint>

namespace suspd::daemon {

// A monotonic time source that can sleep until an absolute time (ns).
class Clock {
public:
    virtual ~Clock() = default;
    // \note Real-time: must not allocate or block.
    virtual std::int64_t now_ns() noexcept = 0;
    // Returns at or after t_ns (or at once if t_ns has passed).
    // \note Real-time: must not allocate; blocks only until t_ns.
    virtual void sleep_until(std::int64_t t_ns) noexcept = 0;
};

// CLOCK_MONOTONIC; sleeps with clock_nanosleep(TIMER_ABSTIME), retried on EINTR
// (an absolute deadline makes the retry exact: no remaining-time arithmetic).
class MonotonicClock final : public Clock {
public:
    std::int64_t now_ns() noexcept override;
    void sleep_until(std::int64_t t_ns) noexcept override;
};

// What one wake-up found.
struct TickTiming {
    std::uint64_t slot = 0;         // grid index k of this tick's deadline (jumps over missed slots)
    std::int64_t deadline_ns = 0;   // t0 + slot * period
    std::int64_t latency_ns = 0;    // now at wake - deadline (>= 0 with a real clock)
    std::uint32_t missed = 0;       // slots skipped just before this one (0 when on time)
};

class LoopTimer {
public:
    // period_ns <= 0 is treated as 1 ns (the daemon validates the rate before this).
    LoopTimer(Clock& clock, std::int64_t period_ns) noexcept;

    // The first wait_next() targets t0_ns (slot 0).
    // \note Real-time: no allocation.
    void start_at(std::int64_t t0_ns) noexcept;
    // start_at(now + period).
    // \note Real-time: no allocation.
    void start() noexcept;

    // Sleeps to the next deadline and returns its timing. When called after the next
    // deadline has already passed (the work overran), skips to the first slot whose
    // deadline is still ahead, counts the skipped slots and sleeps to that one.
    // Arriving exactly on a deadline is on time.
    // \note Real-time: no allocation, no lock; sleeps only in Clock::sleep_until.
    TickTiming wait_next() noexcept;

    std::int64_t period_ns() const noexcept { return period_; }
    std::int64_t next_deadline_ns() const noexcept { return t0_ + static_cast<std::int64_t>(next_slot_) * period_; }
    std::uint64_t next_slot() const noexcept { return next_slot_; }             // slot the next wait targets
    std::uint64_t ticks() const noexcept { return ticks_; }                     // wake-ups so far
    std::uint64_t overrun_ticks() const noexcept { return overrun_ticks_; }     // wake-ups that followed an overrun
    std::uint64_t missed_slots() const noexcept { return missed_slots_; }       // slots skipped in total
    // Wake-ups in a row that followed an overrun; 0 after an on-time one. The supervisor
    // latches FaultCause::Overruns when this reaches its limit.
    std::uint32_t consecutive_overruns() const noexcept { return consecutive_; }

private:
    Clock& clock_;
    std::int64_t period_;
    std::int64_t t0_ = 0;
    std::uint64_t next_slot_ = 0;
    std::uint64_t ticks_ = 0, overrun_ticks_ = 0, missed_slots_ = 0;
    std::uint32_t consecutive_ = 0;
};

}  // namespace suspd::daemon
