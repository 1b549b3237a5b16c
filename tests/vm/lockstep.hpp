// Lock-step pacing of the bench emulator by the controller's valve writes (--lockstep).
//
// Free-running, the emulator and the controller tick on two clocks of the same period whose
// phase is arbitrary; a tick of one that overlaps a period of the other hands over a sample
// one period late, and at 200 Hz the SMC-NDOB loop has no margin for one period of delay (it
// goes unstable). In lock-step the emulator starts each period when the controller's new
// valve command appears on the valve channel's loopback, so every period applies the command
// computed from the previous period's sensors, as in `suspd sim`: read valve -> step the
// plant -> write sensors -> wait for the next command.
// A command equal to the previous one leaves no trace: the period then starts anyway half a
// period after the write was expected (the fallback), so a controller that repeats itself, or
// misses a tick, costs one period of the plant running on the held command and no more.
#pragma once
#include <comedilib.h>

#include "bench_io.hpp"

namespace suspd::vmtest {

struct LockstepStats {
    long triggered = 0;      // periods started by a new valve code
    long fallbacks = 0;      // periods started by the fallback deadline
    long polls = 0;          // valve reads while waiting
    double max_wait_us = 0;  // longest wait for a period start
};

class Lockstep {
public:
    // \note Not real-time safe (trivial). period_ns: the common period; poll_ns: how often the
    // valve channel is read while waiting.
    Lockstep(long long period_ns, long long poll_ns) noexcept;
    // \note Real-time. Period 0 starts at now_ns (without waiting) on the valve code `code`;
    // until the first new code arrives the periods follow one another at the period.
    void start(long long now_ns, lsampl_t code) noexcept;
    // \note Real-time. Waits for the valve code to differ from the last one returned, or for
    // the fallback deadline; returns the code to apply in `code`, false on an I/O error.
    bool wait(BenchIo& io, lsampl_t& code) noexcept;
    const LockstepStats& stats() const noexcept { return st_; }

private:
    long long period_, poll_;
    long long expect_ = 0;  // ns, when the controller's last write was seen (or assumed)
    lsampl_t last_ = 0;
    LockstepStats st_;
};

}  // namespace suspd::vmtest
