// suspd: parse the command line and hand over to the subcommand.
#include <CLI/CLI.hpp>

#include "suspd/daemon/commands.hpp"

int main(int argc, char** argv) {
    CLI::App app{"suspd: active-suspension controller for the pneumatic quarter-car bench"};
    app.require_subcommand(1);
    suspd::daemon::SimArgs sim;
    suspd::daemon::add_sim_command(app, sim);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : suspd::daemon::kExitBadInput;
    }
    if (app.got_subcommand("sim")) return suspd::daemon::run_sim_command(sim);
    return suspd::daemon::kExitBadInput;
}
