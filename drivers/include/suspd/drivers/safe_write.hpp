// The minimal safe write behind `suspd safe-output` (systemd ExecStopPost=, after a crash):
// one comedi_data_write of the valve's safe voltage on the AO subdevice, nothing else.
// It does not check the board, configure or reset counters, or touch any other subdevice.
#pragma once
#include <string>
#include <vector>

#include "suspd/drivers/channel_map.hpp"
#include "suspd/drivers/comedi_api.hpp"

namespace suspd::drivers {

struct SafeOutputSpec {
    std::string device;
    int ao_subdevice = -1;         // -1: find the AO subdevice (comedi_find_subdevice_by_type)
    int channel = 0;               // AO channel of the valve
    int range = 0;
    double safe_v = 0.0;           // V
    std::string calibration_file;  // empty: comedilib's default path for the device
    bool force = false;            // write even if another process holds the AO subdevice
};

struct SafeWriteResult {
    bool ok = false;
    std::string message;                // what was done, or why not and what to do
    std::vector<std::string> warnings;  // e.g. no calibration file: nominal conversion
    int err = 0;                        // errno of the call that failed (0 if none)
    lsampl_t code = 0;                  // the code written (when ok)
    bool locked = false;                // the AO subdevice was locked for the write
};

// The valve's entry of a channel map as a spec (device, channel, range, safe voltage,
// calibration file).
SafeOutputSpec safe_output_spec(const ChannelMap& m);

// \note Not real-time safe; never throws. Opens s.device, finds the AO subdevice (unless
// given), locks it (comedi_lock), converts s.safe_v with the soft calibration (else the
// nominal conversion, with a warning), writes that one code, unlocks and closes.
// If another process holds the AO subdevice (EBUSY, suspd running): refuses, unless s.force,
// in which case it writes without the lock; the kernel then refuses the write with EACCES
// (comedi_lock is not advisory), which is reported as a failure with what to do instead.
SafeWriteResult write_safe_voltage(const ComediApi& api, const SafeOutputSpec& s) noexcept;

}  // namespace suspd::drivers
