// `suspd run`: the daemon. Parse, load and validate the configuration, then hand over to
// the Daemon (service/daemon.hpp), which runs the start-up sequence and its reverse.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <memory>

#include "commands.hpp"
#include "suspd/config/daemon_config.hpp"
#include "suspd/service/loop_reporter.hpp"

namespace suspd::daemon {

void add_run_command(CLI::App& app, RunArgs& a) {
    CLI::App* r = app.add_subcommand("run", "Run the real-time controller (the systemd service)");
    DaemonOptions& d = a.daemon;
    r->add_option("--config", a.config, "Daemon configuration (e.g. config/bench.yaml)")->required();
    r->add_option("--backend", d.backend, "DAQ backend: comedi or sim (default: the config's)")
        ->check(CLI::IsMember({"comedi", "sim"}));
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
