// The subcommands of suspd. Each returns the process exit code:
// 0 success, 2 bad input (config, arguments, device), 3 the run failed (plant or loop).
#pragma once
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace suspd::daemon {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitRunFailed = 3;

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

}  // namespace suspd::daemon
