// Log lines about the loop, from its snapshots, on the main thread: state changes and
// faults at once, overrun and drop warnings at most every 5 s. The loop itself never logs.
#pragma once
#include <chrono>
#include <cstdint>

#include "suspd/realtime/histogram.hpp"
#include "suspd/realtime/loop_messages.hpp"

namespace suspd::daemon {

class LoopReporter {
public:
    // `latency` is read (O(bins)) only for a warning, at most every 5 s.
    void report(const LoopSnapshot& s, std::chrono::steady_clock::time_point now, const LatencyHistogram& latency);

private:
    FaultCause last_fault_ = FaultCause::None;
    LoopState last_state_ = LoopState::Idle;
    std::uint64_t overruns_ = 0, drops_ = 0;
    std::chrono::steady_clock::time_point next_{};
};

// Logs to stderr. Under systemd (JOURNAL_STREAM) each line starts with its syslog
// priority, <3> for an error, and the journal stamps time and unit; elsewhere a timestamp.
void setup_logging();

}  // namespace suspd::daemon
