// `suspd tune` (issue: model-based tuning).
#pragma once

namespace CLI {
class App;
}

namespace suspd::daemon {

struct TuneArgs;
// Registers the subcommand; the returned args are filled by parsing and live as long as app.
TuneArgs& add_tune_command(CLI::App& app);
int run_tune_command(const TuneArgs& args);

}  // namespace suspd::daemon
