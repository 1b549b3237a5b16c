// Builds the DAQ backend the configuration names (comedi: the card; sim: the bench model;
// replay: a recording's raw inputs, prefetched off the loop thread).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "suspd/config/daemon_config.hpp"
#include "suspd/drivers/daq.hpp"

namespace suspd::daemon {

// \note Not real-time. Throws config::ConfigError (a bad scenario) or drivers::DaqError.
// Not yet opened: the caller opens it with cfg.channels.
// `replay_from` is the recording for the replay backend.
std::unique_ptr<drivers::Daq> make_daq(const config::DaemonConfig& cfg, const std::string& backend,
                                       const std::string& replay_from = "");

}  // namespace suspd::daemon
