#include "suspd/service/loop_reporter.hpp"

#include <spdlog/spdlog.h>

#include <cstdlib>

namespace suspd::daemon {

void LoopReporter::report(const LoopSnapshot& s, std::chrono::steady_clock::time_point now,
                          const LatencyHistogram& latency) {
    if (s.fault != last_fault_) {
        if (s.fault != FaultCause::None)
            spdlog::error("FAULT at tick {}: {}; the valve is at its safe voltage (suspctl reset to clear)",
                          s.fault_tick, to_string(s.fault));
        last_fault_ = s.fault;
    }
    if (s.state != last_state_) {
        spdlog::info("state {} -> {}", to_string(last_state_), to_string(s.state));
        last_state_ = s.state;
    }
    if (now < next_) return;
    if (s.overruns > overruns_ || s.drops > drops_) {
        const LatencyFigures l = latency.figures();
        spdlog::warn("{} overrun(s) ({} missed ticks) and {} telemetry drop(s) so far; latency p99 {:.1f} us, max {:.1f} us",
                     s.overruns, s.missed, s.drops, l.p99_us, l.max_us);
        overruns_ = s.overruns;
        drops_ = s.drops;
        next_ = now + std::chrono::seconds(5);
    }
}

void setup_logging() {
    if (std::getenv("JOURNAL_STREAM") != nullptr)
        spdlog::set_pattern("<%l> %v");
    else
        spdlog::set_pattern("%Y-%m-%d %H:%M:%S.%e %l: %v");
}

}  // namespace suspd::daemon
