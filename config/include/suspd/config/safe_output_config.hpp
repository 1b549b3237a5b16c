// What `suspd safe-output` (the unit's ExecStopPost=, run after a crash) needs of the
// config, and nothing more: the device, the valve's AO channel, range and safe voltage,
// the calibration file, the backend and the socket (for the instance lock). Read
// leniently: the rest of the file may be invalid — a gains file edited badly while the
// daemon ran must not stop the valve from being made safe.
#pragma once
#include <string>
#include <vector>

#include "suspd/drivers/channel_map.hpp"

namespace suspd::config {

struct SafeOutputConfig {
    std::string backend = "comedi";
    // Only device, calibration_file and valve are read; the rest keeps ChannelMap's defaults.
    // drivers::safe_output_spec() turns it into the write.
    drivers::ChannelMap channels{};
    std::string socket_path = "/run/suspd/control.sock";
    // What could not be read (the default kept instead), each naming file:line and key.
    std::vector<std::string> warnings;
};

// Never throws: a part that cannot be read keeps the bench default and adds a warning.
SafeOutputConfig load_safe_output_config(const std::string& path) noexcept;

}  // namespace suspd::config
