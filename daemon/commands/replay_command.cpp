// `suspd replay` (placeholder while it is being built).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "commands.hpp"

namespace suspd::daemon {

void add_replay_command(CLI::App& app, ReplayArgs& a) {
    CLI::App* s = app.add_subcommand("replay", "(being built)");
    (void)a;
    (void)s;
}

int run_replay_command(const ReplayArgs& a) {
    (void)a;
    std::fprintf(stderr, "suspd replay: not built yet\n");
    return kExitBadInput;
}

}  // namespace suspd::daemon
