#include "comedi_common.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace suspd::drivers::detail {

std::string errno_text(int err) { return err != 0 ? std::strerror(err) : "unknown error"; }

std::string open_error(const std::string& path, int err) {
    const std::string head = "cannot open " + path + ": ";
    switch (err) {
        case ENOENT:
            return head + "no such device node. Is the card's driver loaded (modprobe ni_pcimio) and is "
                          "`device` in the channel map right?";
        case EACCES:
        case EPERM:
            return head + "permission denied. Add the user to group iocard (the udev rule makes comedi "
                          "nodes 0660 root:iocard), e.g. `sudo usermod -aG iocard $USER`, then log in again";
        case ENODEV:
        case ENXIO:
            return head + "no board is attached to this device (" + std::strerror(err) +
                   "). Load ni_pcimio, or attach a legacy device with comedi_config";
        default:
            return head + errno_text(err) + ". Check that it is a comedi device node";
    }
}

std::string lock_error(const std::string& device, int sub, int err) {
    if (err == EBUSY)
        return "the card's subdevice " + std::to_string(sub) + " is locked by another process (is suspd already "
               "running? `systemctl status suspd`); nothing was written to " + device;
    return "cannot lock subdevice " + std::to_string(sub) + " of " + device + ": " + errno_text(err) +
           "; nothing was written";
}

std::string soft_calibrate_advice(const std::string& device) {
    return "comedi_soft_calibrate drives every AO channel to about -8 V and then +8 V and leaves it there, so "
           "first stop the daemon (`systemctl stop suspd`) and disconnect the valve or shut its air supply; then "
           "run `sudo comedi_soft_calibrate -f " + device + "`; afterwards run `suspd safe-output` before "
           "reconnecting the valve";
}

CalibrationLookup::CalibrationLookup(const ComediApi& api, ComediHandle h, const std::string& device,
                                     const std::string& file, std::vector<std::string>& warnings)
    : api_(api), h_(h), device_(device), path_(file), warnings_(warnings) {
    if (path_.empty()) {
        char* p = api_.get_default_calibration_path(h_);
        if (p != nullptr) path_ = p;
        std::free(p);
    }
    cal_ = path_.empty() ? nullptr : api_.parse_calibration_file(path_.c_str());
    if (cal_ == nullptr)
        warnings_.push_back("no soft calibration for " + device_ + " (cannot read '" + path_ +
                            "'): using the nominal conversion, which carries gain errors of a few percent. "
                            "To create it once: " + soft_calibrate_advice(device_));
}

CalibrationLookup::~CalibrationLookup() {
    if (cal_ != nullptr) api_.cleanup_calibration(cal_);
}

bool CalibrationLookup::converter(unsigned sub, unsigned chan, unsigned range, ComediDirection dir,
                                  const std::string& what, Poly& out) {
    if (cal_ != nullptr && api_.get_softcal_converter(sub, chan, range, dir, cal_, &out) == 0) return true;
    if (cal_ != nullptr)
        warnings_.push_back("calibration file '" + path_ + "' has no entry for " + what +
                            ": using its nominal conversion. To re-calibrate: " + soft_calibrate_advice(device_));
    return api_.get_hardcal_converter(h_, sub, chan, range, dir, &out) == 0;
}

lsampl_t volts_to_code(const Poly& p, double volts, lsampl_t maxdata) noexcept {
    const double y = p.eval(volts);
    if (!(y > 0.0)) return 0;  // also NaN
    const double top = static_cast<double>(maxdata);
    if (y >= top) return maxdata;
    return static_cast<lsampl_t>(std::nearbyint(y));
}

}  // namespace suspd::drivers::detail
