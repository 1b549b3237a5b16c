// The subcommands of suspd. Each returns the process exit code:
// 0 success, 2 bad input (config, arguments, device), 3 the run failed (plant or loop).
#pragma once
#include <string>
#include <vector>

#include "suspd/service/daemon.hpp"
#include "suspd/service/exit_codes.hpp"

namespace CLI {
class App;
}

namespace suspd::daemon {

struct SimArgs {
    std::string scenario = "paper-bump";
    std::string controllers;  // "passive,smc,smc-ndob"; empty: the scenario's
    double rate_hz = 0.0;     // 0: the scenario's
    std::string road_csv;
    std::string gains;
    std::string plant;        // plant file (suspd identify's) over the scenario's plant
    std::vector<std::string> sets;
    bool json = false;
    std::string trace_dir;
    std::string record;     // one controller's run as a recording
    std::string road_from;  // a recording's measured road as the road
};
void add_sim_command(CLI::App& app, SimArgs& args);
int run_sim_command(const SimArgs& args);

struct RunArgs {
    std::string config;
    DaemonOptions daemon;
    std::vector<std::string> sets;
};
void add_run_command(CLI::App& app, RunArgs& args);
int run_run_command(const RunArgs& args);

struct SafeOutputArgs {
    std::string config;
    std::string backend;
    bool force = false;
};
// `suspd safe-output`: write the valve's safe voltage and nothing else (systemd
// ExecStopPost=, so that even a killed daemon leaves the valve safe).
void add_safe_output_command(CLI::App& app, SafeOutputArgs& args);
int run_safe_output_command(const SafeOutputArgs& args);

struct RecordingArgs {
    std::string file;
    bool json = false;
};
// `suspd recording info REC [--json]`: what a recording holds; 0 intact, 1 damaged but
// readable (reported as far as it reads), 2 not a recording.
void add_recording_command(CLI::App& app, RecordingArgs& args);
int run_recording_command(const CLI::App& app, const RecordingArgs& args);

struct ReplayArgs {
    std::string file;
    std::string config;                 // replace the recording's own config
    std::string gains;                  // gain file
    std::vector<std::string> sets;      // KEY=VALUE overrides
    std::string controller;             // replay with this controller wherever one was armed
    bool json = false;
    std::string record;                 // write the replayed ticks as a new recording
};
// `suspd replay REC`: the recording's inputs, flat out, through the same pipeline.
void add_replay_command(CLI::App& app, ReplayArgs& args);
int run_replay_command(const ReplayArgs& args);

struct ReportArgs {
    std::vector<std::string> files;
    std::string png;
    bool json = false;
    std::string weighting;              // empty: metrics.weighting of the recording's config, else iso2631-wk
    bool save = false;                  // --save: also write REC.report.{txt,json,png} next to it
};
// `suspd report REC...`: metrics per armed segment from the measured signals, the figure.
void add_report_command(CLI::App& app, ReportArgs& args);
int run_report_command(const ReportArgs& args);

struct ExportArgs {
    std::string file;
    std::string csv;
    std::string mat;
    std::string events;
};
// `suspd export REC --csv FILE | --mat FILE [--events FILE]`.
void add_export_command(CLI::App& app, ExportArgs& args);
int run_export_command(const ExportArgs& args);

struct WebArgs {
    std::string config;
    std::vector<std::string> sets;
    std::string assets;  // serve the page's files from here (page development)
};
// `suspd web --config FILE`: the browser's live scope and gain panel (web.listen).
void add_web_command(CLI::App& app, WebArgs& args);
int run_web_command(const WebArgs& args);

}  // namespace suspd::daemon
