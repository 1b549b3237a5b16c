// `suspd run`: the daemon. main() runs straight through: parse -> load -> open ->
// zero -> READY -> wait for signals -> clean up in reverse.
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <fstream>

#include "suspd/config/daemon_config.hpp"
#include "suspd/daemon/backend.hpp"
#include "suspd/daemon/commands.hpp"
#include "suspd/daemon/control_socket.hpp"
#include "suspd/daemon/daemon_control.hpp"
#include "suspd/daemon/notify.hpp"
#include "suspd/daemon/pipeline.hpp"
#include "suspd/daemon/recorder.hpp"
#include "suspd/daemon/rt_loop.hpp"
#include "suspd/daemon/signals.hpp"

namespace suspd::daemon {

void add_run_command(CLI::App& app, RunArgs& a) {
    CLI::App* r = app.add_subcommand("run", "Run the real-time controller (the systemd service)");
    r->add_option("--config", a.config, "Daemon configuration (e.g. config/bench.yaml)")->required();
    r->add_option("--backend", a.backend, "DAQ backend: comedi or sim (default: the config's)")
        ->check(CLI::IsMember({"comedi", "sim"}));
    r->add_option("--arm", a.arm, "Arm this controller once zeroing is done (passive, smc, smc-ndob)")
        ->check(CLI::IsMember({"passive", "smc", "smc-ndob"}));
    r->add_option("--duration", a.duration, "Stop after this many seconds, as SIGTERM would")
        ->check(CLI::NonNegativeNumber);
    r->add_option("--record", a.record, "Record every tick from the first into FILE");
    r->add_option("--stats-json", a.stats_json, "Write the run's timing figures as JSON to FILE on exit");
    r->add_flag("--allow-degraded", a.allow_degraded,
                "Run on the card even when real-time set-up fails (loudly: timing is not guaranteed)");
    r->add_option("--set", a.sets, "Override one config value: KEY=VALUE");
}

namespace {

void setup_logging() {
    // Under systemd the journal stamps time and unit; elsewhere keep a timestamp.
    if (std::getenv("JOURNAL_STREAM") != nullptr)
        spdlog::set_pattern("<%l> %v");
    else
        spdlog::set_pattern("%Y-%m-%d %H:%M:%S.%e %l: %v");
}

std::string iso_now() {
    const std::time_t t = std::time(nullptr);
    char buf[64];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
    return buf;
}

// Leaves the valve safe however the function is left.
struct SafeGuard {
    drivers::Daq* daq = nullptr;
    ~SafeGuard() {
        if (daq != nullptr) daq->safe();
    }
};

// Warnings from the loop's counters, at most once per interval (never from the loop itself).
class RateLimitedReporter {
public:
    void report(const LoopSnapshot& s, std::chrono::steady_clock::time_point now) {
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
            spdlog::warn("{} overrun(s) ({} missed ticks) and {} telemetry drop(s) so far; latency p99 {:.1f} us, max {:.1f} us",
                         s.overruns, s.missed, s.drops, s.latency.p99_us, s.latency.max_us);
            overruns_ = s.overruns;
            drops_ = s.drops;
            next_ = now + std::chrono::seconds(5);
        }
    }

private:
    FaultCause last_fault_ = FaultCause::None;
    LoopState last_state_ = LoopState::Idle;
    std::uint64_t overruns_ = 0, drops_ = 0;
    std::chrono::steady_clock::time_point next_{};
};

nlohmann::json recording_header(const config::DaemonConfig& cfg, const std::string& backend) {
    return {{"format", "suspd-recording"},
            {"suspd_version", "0.1.0"},
            {"backend", backend},
            {"rate_hz", cfg.loop.rate_hz},
            {"config_file", cfg.file},
            {"config", cfg.text},
            {"gains", gains_json(cfg.gains)},
            {"start_time", iso_now()}};
}

bool write_stats(const std::string& path, const RtLoop& loop, const std::string& exit_reason) {
    const LoopSnapshot s = loop.final_snapshot();
    nlohmann::json j;
    j["ticks"] = s.tick;
    j["overruns"] = s.overruns;
    j["missed_ticks"] = s.missed;
    j["drops"] = s.drops;
    const LatencyFigures l = loop.latency().figures(), c = loop.compute().figures();
    j["latency_us"] = {{"min", l.min_us}, {"mean", l.mean_us}, {"p99", l.p99_us}, {"p999", l.p999_us}, {"max", l.max_us}};
    j["compute_us"] = {{"min", c.min_us}, {"mean", c.mean_us}, {"p99", c.p99_us}, {"p999", c.p999_us}, {"max", c.max_us}};
    j["final_state"] = to_string(s.state);
    j["exit_reason"] = exit_reason;
    if (s.fault != FaultCause::None) j["last_fault"] = {{"cause", to_string(s.fault)}, {"tick", s.fault_tick}};
    std::ofstream out(path);
    out << j.dump(2) << "\n";
    return static_cast<bool>(out);
}

}  // namespace

int run_run_command(const RunArgs& a) {
    setup_logging();
    config::DaemonConfig cfg;
    try {
        std::vector<config::Override> sets;
        for (const auto& s : a.sets) sets.push_back(config::parse_override(s));
        cfg = config::load_daemon_config(a.config, sets);
    } catch (const config::ConfigError& e) {
        spdlog::error("{}", e.what());
        return kExitBadInput;
    }
    const std::string backend = a.backend.empty() ? cfg.backend : a.backend;
    const bool on_card = backend == "comedi";

    // Signals are blocked before any thread starts, so every thread inherits the mask;
    // the main thread takes them synchronously.
    std::string err;
    SignalFd sigfd;
    if (!block_daemon_signals(&err) || !sigfd.open(&err)) {
        spdlog::error("signal set-up failed: {}", err);
        return kExitBadInput;
    }

    std::unique_ptr<drivers::Daq> daq;
    try {
        daq = make_daq(cfg, backend);
        daq->open(cfg.channels);  // writes the safe voltage once the device is fully set up
    } catch (const config::ConfigError& e) {
        spdlog::error("{}", e.what());
        return kExitBadInput;
    } catch (const drivers::DaqError& e) {
        spdlog::error("{}", e.what());
        return kExitBadInput;
    }
    SafeGuard guard{daq.get()};
    for (const auto& w : daq_warnings(*daq)) spdlog::warn("{}", w);
    spdlog::info("{} backend open; valve at its safe voltage {:.3f} V", backend, daq->last_written());

    // The pipeline, built once: nothing below allocates once the loop runs.
    PipelineSpec spec;
    spec.rate_hz = cfg.loop.rate_hz;
    spec.zero = cfg.channels.zero_samples > 0;
    spec.estimator = cfg.estimator;
    spec.supervisor = cfg.supervisor;
    spec.model = cfg.model;
    spec.gains = cfg.gains;
    Pipeline pipe(*daq, cfg.channels, spec);

    Recorder::Options ro;
    ro.tick_capacity = static_cast<std::size_t>(cfg.recording.queue_ticks);
    ro.block_ticks = static_cast<std::size_t>(cfg.recording.block_ticks);
    Recorder recorder(ro);
    const std::string header = recording_header(cfg, backend).dump();

    // Memory locking and the heap reserve are process-wide: do them before the loop starts.
    RtOptions proc;
    proc.stack_prefault_kib = 0;
    proc.heap_reserve_kib = static_cast<std::size_t>(cfg.loop.prefault_heap_kib);
    proc.fifo_priority = 0;
    proc.check_preempt_rt = on_card;
    RtReport rt = apply_rt_setup(proc);

    RtLoopOptions lo;
    lo.rate_hz = cfg.loop.rate_hz;
    lo.duration_ticks = a.duration > 0 ? static_cast<std::uint64_t>(std::llround(a.duration * cfg.loop.rate_hz)) : 0;
    lo.arm_when_ready = !a.arm.empty();
    control::parse_controller_kind((a.arm.empty() ? cfg.loop.controller : a.arm).c_str(), lo.initial);
    lo.fifo_priority = cfg.loop.priority;
    if (cfg.loop.cpu >= 0) lo.cpus = {cfg.loop.cpu};
    lo.stack_prefault_kib = static_cast<std::size_t>(cfg.loop.prefault_stack_kib);
    MonotonicClock clock;
    RtLoop loop(pipe.tick(), *daq, pipe.controllers(), &recorder, clock, lo);
    const RtReport thread_rt = loop.start();
    rt.steps.insert(rt.steps.end(), thread_rt.steps.begin(), thread_rt.steps.end());
    if (!rt.all_ok()) {
        for (const auto* f : rt.failures()) {
            if (on_card && !a.allow_degraded)
                spdlog::error("real-time set-up: {}: {}", f->step, f->detail);
            else
                spdlog::warn("real-time set-up: {}: {}", f->step, f->detail);
        }
        if (on_card && !a.allow_degraded) {
            spdlog::error("refusing to drive the bench without real-time guarantees; fix the above, or pass "
                          "--allow-degraded to run anyway");
            loop.request_stop();
            loop.join();
            return kExitBadInput;
        }
        if (on_card) spdlog::warn("RUNNING DEGRADED on real hardware (--allow-degraded): timing is not guaranteed");
    }

    if (!a.record.empty() && !recorder.start(a.record, header)) {
        spdlog::error("cannot record to {}: {}", a.record, recorder.last_error());
        loop.request_stop();
        loop.join();
        return kExitBadInput;
    }

    DaemonControl control(loop, recorder, cfg, header);
    std::unique_ptr<ControlSocket> sock;
    try {
        sock = std::make_unique<ControlSocket>(cfg.socket.path, control, cfg.socket.group);
        sock->start();
    } catch (const std::exception& e) {
        spdlog::error("control socket: {}", e.what());
        loop.request_stop();
        loop.join();
        if (recorder.recording()) recorder.stop();
        return kExitBadInput;
    }

    loop.go();
    spdlog::info("loop running at {} Hz; zeroing the sensors at rest ({} samples)", cfg.loop.rate_hz,
                 cfg.channels.zero_samples);

    WatchdogPinger pinger(watchdog_ping_interval_ns());
    RateLimitedReporter reporter;
    bool ready = false;
    std::string exit_reason;
    auto next_status = std::chrono::steady_clock::now();
    while (exit_reason.empty()) {
        pollfd p{sigfd.fd(), POLLIN, 0};
        ::poll(&p, 1, 20);
        const auto now = std::chrono::steady_clock::now();
        if (p.revents & POLLIN) {
            while (auto s = sigfd.read()) {
                if (s->signo == SIGHUP) {
                    const Reply r = control.reload_gains();
                    if (r.ok)
                        spdlog::info("SIGHUP: gains reloaded, in force from tick {}", r.data["tick"].get<std::uint64_t>());
                    else
                        spdlog::error("{}", r.error);
                } else {
                    exit_reason = signal_name(s->signo);
                    spdlog::info("{} from pid {}: stopping", exit_reason, s->sender_pid);
                }
            }
        }
        const LoopSnapshot snap = control.refresh();
        reporter.report(snap, now);
        if (!ready && loop.zeroed()) {
            ready = true;
            notify_ready();
            spdlog::info("sensors zeroed; READY ({})", a.arm.empty() ? "IDLE: waiting for suspctl arm"
                                                                     : "arming " + a.arm);
        }
        if (pinger.should_ping(loop.ticks(), clock.now_ns())) notify_watchdog();
        if (now >= next_status) {
            notify_status(control.status_line());
            next_status = now + std::chrono::seconds(1);
        }
        if (loop.finished()) exit_reason = "duration";
        if (!loop.running() && loop.ticks() > 0 && exit_reason.empty()) exit_reason = "loop stopped";
    }

    // Clean up in reverse: the loop (it writes the safe voltage on its way out), the
    // socket, the recording (drained to the last tick), the device.
    notify_stopping();
    loop.request_stop();
    loop.join();
    daq->safe();
    sock->stop();
    int rc = kExitOk;
    if (recorder.recording()) {
        const RecordingSummary s = recorder.stop();
        if (!s.ok) {
            spdlog::error("recording {}: {}", s.path, s.error);
            rc = kExitRunFailed;
        } else {
            spdlog::info("recording {}: {} ticks, {} events, {} dropped", s.path, s.ticks, s.events, s.tick_drops);
        }
    }
    if (!a.stats_json.empty() && !write_stats(a.stats_json, loop, exit_reason)) {
        spdlog::error("cannot write {}", a.stats_json);
        rc = kExitRunFailed;
    }
    daq->close();
    guard.daq = nullptr;
    spdlog::info("stopped ({}); valve at its safe voltage", exit_reason);
    return rc;
}

void add_safe_output_command(CLI::App& app, SafeOutputArgs& a) {
    CLI::App* s = app.add_subcommand("safe-output", "Open the DAQ and write the valve's safe voltage, then exit");
    s->add_option("--config", a.config, "Daemon configuration")->required();
    s->add_option("--backend", a.backend, "comedi or sim (default: the config's)")->check(CLI::IsMember({"comedi", "sim"}));
}

int run_safe_output_command(const SafeOutputArgs& a) {
    setup_logging();
    try {
        const config::DaemonConfig cfg = config::load_daemon_config(a.config);
        auto daq = make_daq(cfg, a.backend.empty() ? cfg.backend : a.backend);
        daq->open(cfg.channels);
        const drivers::Status st = daq->safe();
        daq->close();
        if (st != drivers::Status::Ok) {
            spdlog::error("writing the safe voltage failed: {}", drivers::to_string(st));
            return kExitRunFailed;
        }
        spdlog::info("valve at its safe voltage {:.3f} V", cfg.channels.valve.safe_v);
        return kExitOk;
    } catch (const std::exception& e) {
        spdlog::error("{}", e.what());
        return kExitBadInput;
    }
}

}  // namespace suspd::daemon
