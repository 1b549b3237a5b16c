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
    std::vector<std::string> sets;
    bool json = false;
    std::string trace_dir;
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

}  // namespace suspd::daemon
