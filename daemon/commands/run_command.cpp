// `suspd run`: the daemon. Parse, load and validate the configuration, then hand over to
// the Daemon (service/daemon.hpp), which runs the start-up sequence and its reverse.
#include <spdlog/spdlog.h>

#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <memory>

#include "commands.hpp"
#include "suspd/config/daemon_config.hpp"
#include "suspd/offline/replay.hpp"
#include "suspd/offline/report_files.hpp"
#include "suspd/recording/recording_info.hpp"
#include "suspd/service/loop_reporter.hpp"

namespace suspd::daemon {

void add_run_command(CLI::App& app, RunArgs& a) {
    CLI::App* r = app.add_subcommand("run", "Run the real-time controller (the systemd service)");
    DaemonOptions& d = a.daemon;
    r->add_option("--config", a.config, "Daemon configuration (e.g. config/bench.yaml)")->required();
    r->add_option("--backend", d.backend, "DAQ backend: comedi, sim or replay (default: the config's)")
        ->check(CLI::IsMember({"comedi", "sim", "replay"}));
    r->add_option("--replay-from", d.replay_from,
                  "With --backend replay: run on this recording's inputs at its rate (its channel map and "
                  "calibration; until its end unless --duration)");
    r->add_option("--arm", d.arm, "Arm this controller once zeroing is done (passive, smc, smc-ndob)")
        ->check(CLI::IsMember({"passive", "smc", "smc-ndob"}));
    r->add_option("--duration", d.duration_s, "Stop after this many seconds, as SIGTERM would")
        ->check(CLI::NonNegativeNumber);
    r->add_option("--record", d.record, "Record every tick from the first into FILE");
    r->add_option("--stats-json", d.stats_json, "Write the run's timing figures as JSON to FILE on exit");
    r->add_flag("--allow-degraded", d.allow_degraded,
                "Run on the card even when real-time set-up fails (loudly: timing is not guaranteed)");
    r->add_option("--set", a.sets, "Override one config value: KEY=VALUE");
}

namespace {

// The config a recording of this run carries: the replayed recording's channels and rate in
// place of the file's, so that a recording of a live replay replays in turn.
std::string with_recorded_wiring(const std::string& text, const std::string& recorded, double rate_hz) {
    try {
        YAML::Node root = YAML::Load(text);
        if (!recorded.empty()) {
            const YAML::Node rec = YAML::Load(recorded);
            if (rec["channels"]) root["channels"] = rec["channels"];
        }
        root["loop"]["rate"] = rate_hz;
        YAML::Emitter out;
        out << root;
        return std::string(out.c_str()) + "\n";
    } catch (const YAML::Exception&) {
        return text;  // both texts were emitted by the loader; this does not happen
    }
}

// --backend replay: the recording decides what its raw inputs mean (channel map, zeroing,
// rate); the config keeps the rest (socket, recording directory, supervisor, gains).
bool prepare_replay(config::DaemonConfig& cfg, DaemonOptions& d) {
    if (d.backend != "replay") {
        if (d.replay_from.empty()) return true;
        spdlog::error("--replay-from needs --backend replay");
        return false;
    }
    if (d.replay_from.empty()) {
        spdlog::error("--backend replay needs --replay-from RECORDING");
        return false;
    }
    try {
        RecordingReader rd;
        if (!rd.open(d.replay_from)) throw std::runtime_error(rd.error());
        const RecordedSetup setup = parse_recorded_setup(rd.header_json());
        if (!(setup.rate_hz >= 10.0 && setup.rate_hz <= 20000.0))
            throw std::runtime_error("recorded at " + std::to_string(setup.rate_hz) +
                                     " Hz, outside the daemon's loop.rate range [10, 20000]");
        const ReplayPlan plan = plan_replay(setup, {});
        cfg.channels.chassis = plan.map.chassis;
        cfg.channels.wheel = plan.map.wheel;
        cfg.channels.road = plan.map.road;
        cfg.channels.accel = plan.map.accel;
        cfg.channels.valve = plan.map.valve;
        cfg.channels.zero_samples = plan.map.zero_samples;
        if (cfg.loop.rate_hz != setup.rate_hz)
            spdlog::warn("loop.rate {} Hz replaced by the recording's {} Hz", cfg.loop.rate_hz, setup.rate_hz);
        cfg.loop.rate_hz = setup.rate_hz;
        cfg.text = with_recorded_wiring(cfg.text, setup.config_text, setup.rate_hz);
        const RecordingInfo info = summarize_recording(d.replay_from);
        if (info.ticks == 0) throw std::runtime_error("the recording holds no ticks");
        if (d.duration_s == 0.0) {
            d.duration_s = static_cast<double>(info.ticks) / setup.rate_hz;
            spdlog::info("replay of {}: {} ticks, {:.3f} s", d.replay_from, info.ticks, d.duration_s);
        }
    } catch (const std::exception& e) {
        spdlog::error("--replay-from {}: {}", d.replay_from, e.what());
        return false;
    }
    return true;
}

}  // namespace

int run_run_command(const RunArgs& args) {
    setup_logging();
    RunArgs a = args;
    config::DaemonConfig cfg;
    try {
        std::vector<config::Override> sets;
        for (const auto& s : a.sets) sets.push_back(config::parse_override(s));
        cfg = config::load_daemon_config(a.config, sets);
    } catch (const config::ConfigError& e) {
        spdlog::error("{}", e.what());
        return kExitBadInput;
    }
    if (!prepare_replay(cfg, a.daemon)) return kExitBadInput;
    // An experiment's end report: the code of `suspd report --save`, on its closed recording
    // (LoopCommands runs this on a thread of its own, never the loop's or the socket's).
    a.daemon.report_maker = [](const std::string& recording) {
        const ReportFiles f = write_report_files(recording);
        if (!f.ok()) throw std::runtime_error(f.error);
        if (!f.png_error.empty()) spdlog::warn("experiment report: no figure: {}", f.png_error);
        return f.written;
    };
    std::unique_ptr<Daemon> daemon;
    try {
        daemon = std::make_unique<Daemon>(cfg, a.daemon);
    } catch (const StartupError& e) {
        spdlog::error("{}", e.what());
        return e.exit_code;
    } catch (const std::exception& e) {  // the instance lock, a resource limit, ...
        spdlog::error("{}", e.what());
        return kExitBadInput;
    }
    try {
        return daemon->run();
    } catch (const std::exception& e) {
        // The Daemon's destructor still stops the loop on a safe tick and drains the recording.
        spdlog::critical("suspd run: {}; stopping with the valve at its safe voltage", e.what());
        return kExitRunFailed;
    }
}

}  // namespace suspd::daemon
