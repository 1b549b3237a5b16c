// Internal to drivers/: what ComediDaq::open and write_safe_voltage share (messages, the
// calibration look-up, volts -> code). Not real-time, except volts_to_code.
#pragma once
#include <string>
#include <vector>

#include "suspd/drivers/comedi_api.hpp"

namespace suspd::drivers::detail {

// strerror(err), or "unknown error" for 0.
std::string errno_text(int err);
// Why comedi_open(path) failed with `err`, and what to do about it.
std::string open_error(const std::string& path, int err);
// comedi_lock(sub) failed with `err` (EBUSY: another process holds the subdevice).
std::string lock_error(const std::string& device, int sub, int err);
// How to (re)create the soft calibration, the caution first: comedi_soft_calibrate drives
// every AO channel, the valve's included, to about -8 V and then +8 V and leaves it there.
std::string soft_calibrate_advice(const std::string& device);

// The soft-calibration file of a device (`file`, or comedilib's default path when empty),
// parsed once and released on destruction; falls back on the nominal conversion per channel,
// adding a warning each time it does.
class CalibrationLookup {
public:
    CalibrationLookup(const ComediApi& api, ComediHandle h, const std::string& device, const std::string& file,
                      std::vector<std::string>& warnings);
    ~CalibrationLookup();
    CalibrationLookup(const CalibrationLookup&) = delete;
    CalibrationLookup& operator=(const CalibrationLookup&) = delete;

    // The file's polynomial for (sub, chan, range, dir), else the nominal one (with a warning);
    // false when there is neither. `what` names the channel in messages ("AO channel 0 ...").
    bool converter(unsigned sub, unsigned chan, unsigned range, ComediDirection dir, const std::string& what,
                   Poly& out);
    bool loaded() const noexcept { return cal_ != nullptr; }
    const std::string& path() const noexcept { return path_; }

private:
    const ComediApi& api_;
    ComediHandle h_;
    std::string device_, path_;
    std::vector<std::string>& warnings_;
    ComediCalibration* cal_ = nullptr;
};

// \note Real-time: the code a volts -> code polynomial gives, rounded to nearest and clamped
// to [0, maxdata] (NaN -> 0).
lsampl_t volts_to_code(const Poly& p, double volts, lsampl_t maxdata) noexcept;

}  // namespace suspd::drivers::detail
