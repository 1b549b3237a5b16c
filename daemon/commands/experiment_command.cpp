// `suspd experiment FILE --backend sim`: an experiment (config/experiments/) on the
// simulated bench, flat out, through the loop's own pipeline, road shaper and sequencer;
// recorded, then reported (text, JSON, figure) next to the recording. On the bench, the
// daemon runs the same experiment in its loop: `suspctl experiment start FILE`.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "experiment_command.hpp"
#include "suspd/config/daemon_config.hpp"
#include "suspd/config/error.hpp"
#include "suspd/config/experiment.hpp"
#include "suspd/offline/experiment_run.hpp"
#include "suspd/offline/report_files.hpp"

namespace suspd::daemon {

namespace fs = std::filesystem;

ExperimentArgs& add_experiment_command(CLI::App& app) {
    static ExperimentArgs a;
    CLI::App* s = app.add_subcommand(
        "experiment",
        "Run an experiment (the paper's Section 5 routine: a road profile through the road servo, each "
        "controller in turn, settle between) on the simulated bench, flat out, and report it. Exit status: 0 "
        "done, 2 bad input, 3 the experiment stopped early (a FAULT: the report says where and why)");
    s->add_option("file", a.file, "Experiment: a name from config/experiments (paper-exp-sin, paper-exp-bump) or a file")
        ->required();
    s->add_option("--backend", a.backend, "DAQ backend: sim (on the bench, run it in the daemon: "
                                          "suspctl experiment start FILE)")
        ->check(CLI::IsMember({"sim"}));
    s->add_option("--config", a.config, "Daemon configuration (default: the simulated bench's, config/sim.yaml)");
    s->add_option("--set", a.sets, "Override one config value: KEY=VALUE (daemon config keys)");
    s->add_option("--record", a.record,
                  "Recording file (default: NAME-YYYYmmddTHHMMSSZ.rec in the current directory)");
    s->add_flag("--no-report", a.no_report, "Record only; `suspd report REC --save` makes the report later");
    s->add_flag("--json", a.json, "Print the report as JSON instead of the table");
    return a;
}

namespace {

std::string stamp_utc() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char b[32];
    std::strftime(b, sizeof b, "%Y%m%dT%H%M%SZ", &tm);
    return b;
}

}  // namespace

int run_experiment_command(const ExperimentArgs& a) {
    config::DaemonConfig cfg;
    config::ExperimentSpec spec;
    try {
        std::vector<config::Override> sets;
        for (const std::string& s : a.sets) sets.push_back(config::parse_override(s));
        cfg = config::load_daemon_config(a.config.empty() ? config::shipped_config_file("sim.yaml") : a.config, sets);
        spec = config::load_experiment(a.file);
    } catch (const config::ConfigError& e) {
        std::fprintf(stderr, "suspd experiment: %s\n", e.what());
        return kExitBadInput;
    }
    ExperimentRunOptions opt;
    opt.live_report = !a.no_report;
    opt.recording = a.record.empty() ? spec.name + "-" + stamp_utc() + ".rec" : a.record;
    std::error_code ec;
    if (fs::exists(opt.recording, ec)) {
        std::fprintf(stderr, "suspd experiment: %s exists: give another --record\n", opt.recording.c_str());
        return kExitBadInput;
    }
    ExperimentRunResult res;
    const auto t0 = std::chrono::steady_clock::now();
    try {
        res = run_experiment_sim(cfg, spec, opt);
    } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "suspd experiment: %s\n", e.what());
        return kExitBadInput;
    } catch (const config::ConfigError& e) {
        std::fprintf(stderr, "suspd experiment: %s\n", e.what());
        return kExitBadInput;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "suspd experiment: %s: %llu ticks (%.1f s of bench time) in %.1f s; ended: %s%s%s\n",
                 res.recording.c_str(), static_cast<unsigned long long>(res.ticks), res.sim_seconds, wall,
                 res.end.end_reason, res.end.end_fault != FaultCause::None ? ", fault " : "",
                 res.end.end_fault != FaultCause::None ? to_string(res.end.end_fault) : "");
    int rc = std::string(res.end.end_reason) == "done" ? kExitOk : kExitRunFailed;
    if (res.report) {
        // The live report: the same builder `suspd report` runs over the file.
        const std::vector<RecordingReport> rs{*res.report};
        if (a.json)
            std::cout << report_json(rs).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        else
            std::cout << report_text(rs);
        std::cout.flush();
        const ReportFiles f = write_report_files(*res.report);
        for (const std::string& w : f.written) std::fprintf(stderr, "suspd experiment: wrote %s\n", w.c_str());
        if (!f.png_error.empty()) std::fprintf(stderr, "suspd experiment: no figure: %s\n", f.png_error.c_str());
        if (!f.ok()) {
            std::fprintf(stderr, "suspd experiment: the report was not saved: %s\n", f.error.c_str());
            if (rc == kExitOk) rc = kExitBadInput;
        }
    }
    return rc;
}

}  // namespace suspd::daemon
