// `suspd experiment FILE --backend sim` (experiment_command.cpp).
#pragma once
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace suspd::daemon {

struct ExperimentArgs {
    std::string file;
    std::string backend = "sim";
    std::string config;
    std::vector<std::string> sets;
    std::string record;
    bool no_report = false;
    bool json = false;
};
ExperimentArgs& add_experiment_command(CLI::App& app);
int run_experiment_command(const ExperimentArgs& a);

}  // namespace suspd::daemon
