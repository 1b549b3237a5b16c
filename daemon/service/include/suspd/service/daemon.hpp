// `suspd run` as an object: its members are built in the order of the start-up sequence
// (the checks that open nothing, startup_checks.hpp; signals, the instance lock, DAQ at its
// safe voltage and the fatal-signal handlers, pipeline, recorder, the live telemetry and its
// thread, real-time set-up and loop thread, loop commands, control socket) and torn down in
// reverse, so every way out — a
// start-up failure, a stop signal, an exception — stops the loop on a safe tick, drains the
// recording and leaves the valve at its safe voltage.
#pragma once
#include <memory>
#include <stdexcept>
#include <string>

#include "suspd/config/daemon_config.hpp"
#include "suspd/drivers/daq.hpp"
#include "suspd/realtime/loop_timer.hpp"
#include "suspd/realtime/pipeline.hpp"
#include "suspd/realtime/rt_loop.hpp"
#include "suspd/realtime/tick_tee.hpp"
#include "suspd/recording/recorder.hpp"
#include "suspd/service/control_socket.hpp"
#include "suspd/service/instance_lock.hpp"
#include "suspd/service/loop_commands.hpp"
#include "suspd/service/signals.hpp"
#include "suspd/service/telemetry.hpp"
#include "suspd/service/telemetry_hub.hpp"

namespace suspd::daemon {

struct DaemonOptions {
    std::string backend;      // comedi | sim | replay; empty: the config's daq.backend
    std::string replay_from;  // backend replay: the recording whose inputs the loop reads
    std::string arm;          // controller to arm once zeroing is done; empty: wait IDLE
    double duration_s = 0.0;  // 0: until a stop signal
    std::string record;       // recording file, from the first tick
    std::string stats_json;   // figures written on exit
    bool allow_degraded = false;
    // Makes an experiment's end report from its recording (LoopCommands::set_report_maker;
    // the report code lives above this room, so `run` hands it in). Empty: no report.
    LoopCommands::ReportMaker report_maker;
};

// Start-up failed: the message says why and what to do; `exit_code` is the process's.
class StartupError : public std::runtime_error {
public:
    StartupError(int code, const std::string& what) : std::runtime_error(what), exit_code(code) {}
    int exit_code;
};

class Daemon {
public:
    // Runs the start-up sequence up to a loop thread waiting to tick. Throws StartupError.
    Daemon(const config::DaemonConfig& cfg, const DaemonOptions& opt);
    ~Daemon();
    Daemon(const Daemon&) = delete;
    Daemon& operator=(const Daemon&) = delete;

    // Starts ticking, serves signals, READY, watchdog and status until a stop signal, the
    // duration or the loop's end; then shuts down in reverse. Returns the exit code.
    int run();

private:
    // Leaves the valve safe and closes the device however the daemon ends.
    struct DaqHolder {
        std::unique_ptr<drivers::Daq> daq;
        ~DaqHolder();
    };
    void check_realtime(RtReport report);
    std::string serve();         // the event loop; returns the exit reason
    void on_signal(const ReceivedSignal& s, std::string& exit_reason);
    int shut_down(const std::string& exit_reason);
    void report_recording_health(std::uint64_t& seen_errors);  // a failing disk, in the log

    config::DaemonConfig cfg_;
    DaemonOptions opt_;
    std::string backend_;
    SignalFd signals_;
    InstanceLock lock_;  // before the card is touched: one daemon per bench
    DaqHolder daq_;
    std::unique_ptr<Pipeline> pipe_;
    Recorder recorder_;
    // The loop's records go to the recorder and the live telemetry (always on: it is cheap,
    // and `suspctl watch` and `suspd web` read it through the socket's subscribe).
    TelemetryHub hub_;
    Telemetry telemetry_;
    TickTee tee_;
    std::string header_;
    MonotonicClock clock_;
    std::unique_ptr<RtLoop> loop_;
    std::unique_ptr<LoopCommands> commands_;
    std::unique_ptr<ControlSocket> socket_;
};

}  // namespace suspd::daemon
