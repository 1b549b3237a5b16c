// `suspd identify` (issue: model-based tuning).
#pragma once

namespace CLI {
class App;
}

namespace suspd::daemon {

struct IdentifyArgs;
// Registers the subcommand; the returned args are filled by parsing and live as long as app.
IdentifyArgs& add_identify_command(CLI::App& app);
int run_identify_command(const IdentifyArgs& args);

}  // namespace suspd::daemon
