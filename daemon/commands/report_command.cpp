// `suspd report` (placeholder while it is being built).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "commands.hpp"

namespace suspd::daemon {

void add_report_command(CLI::App& app, ReportArgs& a) {
    CLI::App* s = app.add_subcommand("report", "(being built)");
    (void)a;
    (void)s;
}

int run_report_command(const ReportArgs& a) {
    (void)a;
    std::fprintf(stderr, "suspd report: not built yet\n");
    return kExitBadInput;
}

}  // namespace suspd::daemon
