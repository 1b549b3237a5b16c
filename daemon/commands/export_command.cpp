// `suspd export` (placeholder while it is being built).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "commands.hpp"

namespace suspd::daemon {

void add_export_command(CLI::App& app, ExportArgs& a) {
    CLI::App* s = app.add_subcommand("export", "(being built)");
    (void)a;
    (void)s;
}

int run_export_command(const ExportArgs& a) {
    (void)a;
    std::fprintf(stderr, "suspd export: not built yet\n");
    return kExitBadInput;
}

}  // namespace suspd::daemon
