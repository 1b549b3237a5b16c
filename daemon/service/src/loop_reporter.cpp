#include "suspd/service/loop_reporter.hpp"

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <memory>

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

namespace {
// The sd-daemon(3) priority journald reads off the start of each line ("<3>" an error).
class SyslogPriority final : public spdlog::custom_flag_formatter {
public:
    void format(const spdlog::details::log_msg& m, const std::tm&, spdlog::memory_buf_t& dest) override {
        static constexpr char kPrio[] = {'7', '7', '6', '4', '3', '2', '6'};  // trace, debug, ..., critical, off
        const auto i = static_cast<std::size_t>(m.level);
        dest.push_back(i < sizeof kPrio ? kPrio[i] : '6');
    }
    std::unique_ptr<custom_flag_formatter> clone() const override { return std::make_unique<SyslogPriority>(); }
};
}  // namespace

void setup_logging() {
    // stderr, as a daemon's diagnostics go (the journal under systemd); stdout stays free.
    if (spdlog::get("suspd") == nullptr) spdlog::set_default_logger(spdlog::stderr_color_mt("suspd"));
    auto f = std::make_unique<spdlog::pattern_formatter>();
    if (std::getenv("JOURNAL_STREAM") != nullptr)
        f->add_flag<SyslogPriority>('*').set_pattern("<%*>%v");
    else
        f->set_pattern("%Y-%m-%d %H:%M:%S.%e %l: %v");
    spdlog::set_formatter(std::move(f));
}

}  // namespace suspd::daemon
