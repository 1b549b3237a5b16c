// A recording's config (or scenario) text through the loaders the daemon and `suspd sim`
// use, for replay and report. The loaders read files, so the text goes to a private
// temporary file first; error messages name "(the recording's config)" instead of it.
#pragma once
#include <string>
#include <vector>

#include "suspd/config/daemon_config.hpp"
#include "suspd/config/scenario.hpp"

namespace suspd::daemon {

// The header's `config`: gains_file (a path on the machine that recorded; the header's gains
// are its values) and extends (the text is already merged) are dropped before loading.
// Throws config::ConfigError.
config::DaemonConfig load_recorded_config(const std::string& text, const std::vector<config::Override>& sets = {});
// The header's `scenario.text`, loaded with `opt`. Throws config::ConfigError.
config::Scenario load_recorded_scenario(const std::string& text, const config::ScenarioOptions& opt);

}  // namespace suspd::daemon
