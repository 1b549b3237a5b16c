#include "suspd/service/daemon.hpp"

#include <poll.h>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <fstream>

#include "suspd/config/metric_plant.hpp"
#include "suspd/config/scenario.hpp"
#include "suspd/service/backend.hpp"
#include "suspd/service/exit_codes.hpp"
#include "suspd/service/fatal_handlers.hpp"
#include "suspd/service/loop_reporter.hpp"
#include "suspd/service/notify.hpp"
#include "suspd/service/startup_checks.hpp"
#include "suspd/recording/replay_input.hpp"
#include "suspd/service/status_json.hpp"

namespace suspd::daemon {

namespace {

Recorder::Options recorder_options(const config::RecordingSettings& r) {
    Recorder::Options o;
    o.tick_capacity = static_cast<std::size_t>(r.queue_ticks);
    o.block_ticks = static_cast<std::size_t>(r.block_ticks);
    o.sync_interval = std::chrono::milliseconds(std::llround(r.sync_s * 1000.0));
    return o;
}

// The telemetry's rates and the plant its metrics are normalised by (the report's).
TelemetryOptions telemetry_options(const config::DaemonConfig& cfg, const std::string& backend) {
    TelemetryOptions o;
    o.rate_hz = cfg.loop.rate_hz;
    o.plant = config::metric_plant(cfg, backend);
    o.weighting = cfg.metrics_weighting;
    return o;
}

SignalFd open_signals() {
    // Blocked before any thread starts, so every thread inherits the mask; the main
    // thread takes them synchronously.
    std::string err;
    SignalFd fd;
    if (!block_daemon_signals(&err) || !fd.open(&err)) throw StartupError(kExitBadInput, "signal set-up failed: " + err);
    return fd;
}

std::unique_ptr<drivers::Daq> open_daq(const config::DaemonConfig& cfg, const std::string& backend,
                                       const std::string& replay_from) {
    try {
        auto daq = make_daq(cfg, backend, replay_from);
        daq->open(cfg.channels);  // writes the safe voltage once the device is fully set up
        arm_fatal_handlers(daq.get());
        return daq;
    } catch (const config::ConfigError& e) {
        throw StartupError(kExitBadInput, e.what());
    } catch (const drivers::DaqError& e) {
        if (backend != "comedi") throw StartupError(kExitBadInput, e.what());
        if (device_node_missing(cfg.channels.device))  // gone since check_before_start
            throw StartupError(kExitBadInput, missing_card_message(cfg, ""));
        throw StartupError(kExitBadInput, std::string(e.what()) + " [" + config::key_origin(cfg, "daq.device") + "]");
    }
}

// A recording of a replayed run says whose inputs it holds, so that it replays in turn.
std::string daemon_header(const config::DaemonConfig& cfg, const std::string& backend, const drivers::AiSlots* slots,
                          const DaemonOptions& opt) {
    const std::string& replay_from = opt.replay_from;
    nlohmann::json h = recording_header(cfg, backend, slots);
    if (!opt.arm.empty()) h["controller"] = opt.arm;  // --arm selects it, whatever loop.controller says
    if (backend == "replay") {
        RecordingReader rd;
        if (rd.open(replay_from)) {
            try {
                h["replayed_backend"] = parse_recorded_setup(rd.header_json()).backend;
            } catch (const std::runtime_error&) {  // open_daq has read the same header
            }
        }
        h["replay_of"] = replay_from;
    }
    return h.dump();
}

RtLoopOptions loop_options(const config::DaemonConfig& cfg, const DaemonOptions& opt) {
    RtLoopOptions lo;
    lo.rate_hz = cfg.loop.rate_hz;
    lo.duration_s = opt.duration_s;
    lo.arm_when_ready = !opt.arm.empty();
    lo.fifo_priority = cfg.loop.priority;
    if (cfg.loop.cpu >= 0) lo.cpus = {cfg.loop.cpu};
    lo.stack_prefault_kib = static_cast<std::size_t>(cfg.loop.prefault_stack_kib);
    return lo;
}

PipelineSpec daemon_pipeline(const config::DaemonConfig& cfg, const DaemonOptions& opt) {
    PipelineSpec spec = pipeline_spec(cfg);
    if (!opt.arm.empty()) control::parse_controller_kind(opt.arm.c_str(), spec.controller);
    return spec;
}

bool write_stats(const std::string& path, const RtLoop& loop, const std::string& exit_reason) {
    const LoopSnapshot s = loop.final_snapshot();
    nlohmann::json j;
    j["ticks"] = s.tick;
    j["overruns"] = s.overruns;
    j["missed_ticks"] = s.missed;
    j["drops"] = s.drops;
    j["latency_us"] = figures_brief_json(loop.latency().figures());
    j["compute_us"] = figures_brief_json(loop.compute().figures());
    j["final_state"] = to_string(s.state);
    j["exit_reason"] = exit_reason;
    if (s.fault != FaultCause::None) j["last_fault"] = {{"cause", to_string(s.fault)}, {"tick", s.fault_tick}};
    std::ofstream out(path);
    out << j.dump(2) << "\n";
    return static_cast<bool>(out);
}

}  // namespace

Daemon::DaqHolder::~DaqHolder() {
    if (daq) {
        daq->safe();
        arm_fatal_handlers(nullptr);
        daq->close();
    }
}

Daemon::Daemon(const config::DaemonConfig& cfg, const DaemonOptions& opt)
    : cfg_(cfg),
      opt_(opt),
      backend_(check_before_start(cfg, opt)),  // refusals that need nothing opened come first
      signals_(open_signals()),
      lock_(instance_lock_path(cfg.socket.path)),
      daq_{open_daq(cfg_, backend_, opt.replay_from)},
      recorder_(recorder_options(cfg.recording)),
      hub_(Telemetry::stream_info(telemetry_options(cfg_, backend_))),
      telemetry_(telemetry_options(cfg_, backend_), hub_),
      tee_(&recorder_, &telemetry_),
      header_(daemon_header(cfg, backend_, &daq_.daq->ai_slots(), opt)) {
    for (const auto& w : daq_.daq->warnings()) spdlog::warn("{}", w);

    spdlog::info("{} backend open; valve at its safe voltage {:.3f} V", backend_, daq_.daq->last_written());
    if (backend_ == "replay") spdlog::info("replaying the inputs of {}", opt_.replay_from);
    if (backend_ == "sim")
        spdlog::info("simulated bench: scenario {} ({})", cfg_.sim.scenario, config::resolve_scenario(cfg_.sim.scenario));
    // The pipeline, built once: nothing below allocates once the loop runs.
    pipe_ = std::make_unique<Pipeline>(*daq_.daq, cfg_.channels, daemon_pipeline(cfg_, opt_));

    // Memory locking and the heap reserve are process-wide: done before the loop starts.
    RtOptions proc;
    proc.stack_prefault_kib = 0;
    proc.heap_reserve_kib = static_cast<std::size_t>(cfg_.loop.prefault_heap_kib);
    proc.fifo_priority = 0;
    proc.check_preempt_rt = backend_ == "comedi";
    RtReport rt = apply_rt_setup(proc);
    telemetry_.start();  // before the loop, stopped after it has joined
    loop_ = std::make_unique<RtLoop>(*pipe_, &tee_, clock_, loop_options(cfg_, opt_));
    const RtReport thread_rt = loop_->start();
    rt.steps.insert(rt.steps.end(), thread_rt.steps.begin(), thread_rt.steps.end());
    check_realtime(std::move(rt));

    if (!opt_.record.empty() && !recorder_.start(opt_.record, header_))
        throw StartupError(kExitBadInput, "cannot record to " + opt_.record + ": " + recorder_.last_error());
    commands_ = std::make_unique<LoopCommands>(*loop_, recorder_, cfg_, header_);
    commands_->set_report_maker(opt_.report_maker);
    try {
        socket_ = std::make_unique<ControlSocket>(cfg_.socket.path, *commands_, cfg_.socket.group, ControlSocketLimits{},
                                                  &hub_);
        socket_->start();
    } catch (const std::exception& e) {
        throw StartupError(kExitBadInput, std::string("control socket: ") + e.what());
    }
}

// Reverse order of construction; shut_down() has normally done this already.
Daemon::~Daemon() {
    socket_.reset();
    commands_.reset();
    loop_.reset();  // the loop's last tick is disarmed and writes the safe voltage
    if (recorder_.recording()) recorder_.stop();
}

void Daemon::check_realtime(RtReport rt) {
    if (rt.all_ok()) return;
    const bool on_card = backend_ == "comedi";
    const bool refuse = on_card && !opt_.allow_degraded;
    // Only a transient shortage of lockable memory may pass with a restart; every other
    // failure is the configuration or the environment (exit 2: systemd does not retry).
    bool transient = true;
    for (const auto* f : rt.failures()) {
        transient = transient && f->step == "mlockall" && f->err == EAGAIN;
        if (refuse)
            spdlog::error("real-time set-up: {}: {}", f->step, f->detail);
        else
            spdlog::warn("real-time set-up: {}: {}", f->step, f->detail);
    }
    if (refuse)
        throw StartupError(transient ? kExitRunFailed : kExitBadInput,
                           "refusing to drive the bench without real-time guarantees; fix the above, or pass "
                           "--allow-degraded to run anyway");
    if (on_card) spdlog::warn("RUNNING DEGRADED on real hardware (--allow-degraded): timing is not guaranteed");
}

int Daemon::run() {
    loop_->go();
    spdlog::info("loop running at {} Hz; zeroing the sensors at rest ({} samples)", cfg_.loop.rate_hz,
                 cfg_.channels.zero_samples);
    return shut_down(serve());
}

void Daemon::on_signal(const ReceivedSignal& s, std::string& exit_reason) {
    if (s.signo != SIGHUP) {
        exit_reason = signal_name(s.signo);
        spdlog::info("{} from pid {}: stopping", exit_reason, s.sender_pid);
        return;
    }
    Reply r;
    try {
        r = commands_->reload_gains({"SIGHUP from pid " + std::to_string(s.sender_pid)});
    } catch (const std::exception& e) {  // never end the process over a reload
        r = {false, std::string("SIGHUP: reload failed, old gains kept: ") + e.what(), nullptr};
    }
    if (r.ok)
        spdlog::info("SIGHUP: gains reloaded, in force from tick {}", r.data["tick"].get<std::uint64_t>());
    else
        spdlog::error("{}", r.error);
}

std::string Daemon::serve() {
    WatchdogPinger pinger(watchdog_ping_interval_ns());
    std::uint64_t write_errors = 0;
    LoopReporter reporter;
    bool ready = false;
    std::string exit_reason;
    auto next_status = std::chrono::steady_clock::now();
    while (exit_reason.empty()) {
        pollfd p{signals_.fd(), POLLIN, 0};
        ::poll(&p, 1, 20);
        const auto now = std::chrono::steady_clock::now();
        if (p.revents & POLLIN)
            while (auto s = signals_.read()) on_signal(*s, exit_reason);
        reporter.report(commands_->refresh(), now, loop_->latency());
        commands_->pump();  // an experiment's marks into the recording, and its end
        if (!ready && loop_->zeroed()) {
            ready = true;
            notify_ready();
            spdlog::info("sensors zeroed; READY ({})",
                         opt_.arm.empty() ? "IDLE: waiting for suspctl arm" : "arming " + opt_.arm);
        }
        if (pinger.should_ping(loop_->ticks(), clock_.now_ns())) notify_watchdog();
        if (now >= next_status) {
            notify_status(commands_->status_line());
            next_status = now + std::chrono::seconds(1);
            report_recording_health(write_errors);
        }
        if (loop_->finished()) exit_reason = "duration";
        if (!loop_->running() && loop_->ticks() > 0 && exit_reason.empty()) exit_reason = "loop stopped";
    }
    return exit_reason;
}

void Daemon::report_recording_health(std::uint64_t& seen_errors) {
    const std::uint64_t n = recorder_.write_errors();
    if (n == seen_errors) return;
    const RecorderHealth h = recorder_.health();
    spdlog::error("recording: {} failed block write(s) so far, {} ticks lost: {}", h.write_errors, h.lost_ticks,
                  h.last_error);
    seen_errors = n;
}

int Daemon::shut_down(const std::string& exit_reason) {
    // In reverse: the socket (no new requests), the loop (its last tick writes the safe
    // voltage, after ending a running experiment and bringing the road home), the
    // experiment's last marks, the recording (drained to that tick), the figures; the
    // device last.
    notify_stopping();
    socket_.reset();
    loop_->request_stop();
    loop_->join();
    telemetry_.stop();  // the loop's last records published; nobody is subscribed any more
    commands_->pump_after_stop();  // before the recording closes: its end mark goes in
    daq_.daq->safe();
    int rc = kExitOk;
    if (recorder_.recording()) {
        const RecordingSummary s = recorder_.stop();
        if (!s.ok) {
            spdlog::error("recording {}: {}", s.path, s.error);
            rc = kExitRunFailed;
        } else {
            spdlog::info("recording {}: {} ticks, {} events, {} dropped", s.path, s.ticks, s.events, s.tick_drops);
        }
    }
    if (!opt_.stats_json.empty() && !write_stats(opt_.stats_json, *loop_, exit_reason)) {
        spdlog::error("cannot write {}", opt_.stats_json);
        rc = kExitRunFailed;
    }
    spdlog::info("stopped ({}); valve at its safe voltage", exit_reason);
    return rc;
}

}  // namespace suspd::daemon
