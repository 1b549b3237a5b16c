// write_safe_voltage: open, find AO, lock AO, convert, one data_write, unlock, close.
#include "suspd/drivers/safe_write.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <utility>

#include "comedi_common.hpp"

namespace suspd::drivers {
namespace {

std::string volts(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f V", v);
    return buf;
}

// The device, and the AO lock if taken, released on every path out.
struct Device {
    const ComediApi& api;
    ComediHandle h = nullptr;
    int locked = -1;
    ~Device() {
        if (locked >= 0) (void)api.unlock(h, static_cast<unsigned>(locked));
        if (h != nullptr) (void)api.close(h);
    }
};

SafeWriteResult& fail(SafeWriteResult& r, int err, std::string msg) {
    r.ok = false;
    r.err = err;
    r.message = std::move(msg);
    return r;
}

// Locks the AO subdevice; false (r filled in) when the write must not go ahead.
bool lock_ao(const ComediApi& api, Device& d, int ao, const SafeOutputSpec& s, SafeWriteResult& r) {
    const std::string which = "AO subdevice " + std::to_string(ao) + " of " + s.device;
    if (api.lock(d.h, static_cast<unsigned>(ao)) == 0) {
        d.locked = ao;
        r.locked = true;
        return true;
    }
    const int err = api.last_errno();
    if (err == EBUSY && !s.force) {
        fail(r, EBUSY, "suspd is running and holds the card; it keeps the valve safe itself; use --force to write "
                       "anyway (" + which + " is locked by another process). Nothing was written");
        return false;
    }
    if (err == EBUSY)
        r.warnings.push_back("--force: " + which + " is locked by another process; writing without the lock. The "
                             "kernel refuses instructions on a subdevice another open file has locked (EACCES), so "
                             "the write is expected to fail while that process runs");
    else
        r.warnings.push_back("cannot lock " + which + " (" + detail::errno_text(err) + "); writing without the lock");
    return true;
}

// The safe voltage's code on (ao, channel, range); false (r filled in) when there is none.
bool convert(const ComediApi& api, Device& d, int ao, const SafeOutputSpec& s, SafeWriteResult& r) {
    const auto sub = static_cast<unsigned>(ao);
    const int n = api.get_n_channels(d.h, sub);
    if (s.channel >= n) {
        fail(r, EINVAL, "AO channel " + std::to_string(s.channel) + " does not exist on subdevice " +
                            std::to_string(ao) + " of " + s.device + " (channels 0.." + std::to_string(n - 1) +
                            "): check the valve's `channel`. Nothing was written");
        return false;
    }
    const auto chan = static_cast<unsigned>(s.channel);
    const lsampl_t maxdata = api.get_maxdata(d.h, sub, chan);
    const std::string what = "AO channel " + std::to_string(s.channel) + " range " + std::to_string(s.range) + " (valve)";
    Poly p{};
    detail::CalibrationLookup cal(api, d.h, s.device, s.calibration_file, r.warnings);
    if (!cal.converter(sub, chan, static_cast<unsigned>(s.range), ComediDirection::FromPhysical, what, p)) {
        fail(r, EINVAL, "no conversion polynomial for " + what + " of " + s.device +
                            " (neither soft nor nominal): check the valve's `channel` and `range`. Nothing was written");
        return false;
    }
    r.code = detail::volts_to_code(p, s.safe_v, maxdata);
    return true;
}

SafeWriteResult write_impl(const ComediApi& api, const SafeOutputSpec& s) {
    SafeWriteResult r;
    if (!std::isfinite(s.safe_v) || s.channel < 0 || s.range < 0)
        return fail(r, EINVAL, "safe-output: the safe voltage must be finite and channel and range >= 0. Nothing was written");
    Device d{api};
    d.h = api.open(s.device.c_str());
    if (d.h == nullptr) {
        const int err = api.last_errno();
        return fail(r, err, detail::open_error(s.device, err) + " (nothing was written)");
    }
    int ao = s.ao_subdevice;
    if (ao < 0) ao = api.find_subdevice_by_type(d.h, COMEDI_SUBD_AO, 0);
    if (ao < 0) return fail(r, ENODEV, s.device + " has no analog-output subdevice: the valve cannot be driven");
    if (!lock_ao(api, d, ao, s, r) || !convert(api, d, ao, s, r)) return r;

    const std::string what = volts(s.safe_v) + " (code " + std::to_string(r.code) + ") to AO channel " +
                             std::to_string(s.channel) + " of " + s.device;
    if (api.data_write(d.h, static_cast<unsigned>(ao), static_cast<unsigned>(s.channel), static_cast<unsigned>(s.range),
                       AREF_GROUND, r.code) < 0) {
        const int err = api.last_errno();
        if (err == EACCES)
            return fail(r, err, "writing " + what + " was refused (EACCES): another process (suspd) holds the AO "
                                "subdevice with comedi_lock, and the kernel refuses every instruction on it from any "
                                "other open file, --force or not. Stop it (`systemctl stop suspd`): its exit path "
                                "writes the safe voltage itself");
        return fail(r, err, "writing " + what + " failed: " + detail::errno_text(err));
    }
    r.ok = true;
    r.err = 0;
    r.message = "wrote the safe voltage " + what + (r.locked ? "" : " without the lock");
    return r;
}

}  // namespace

SafeOutputSpec safe_output_spec(const ChannelMap& m) {
    SafeOutputSpec s;
    s.device = m.device;
    s.channel = m.valve.channel;
    s.range = m.valve.range;
    s.safe_v = m.valve.safe_v;
    s.calibration_file = m.calibration_file;
    return s;
}

SafeWriteResult write_safe_voltage(const ComediApi& api, const SafeOutputSpec& s) noexcept {
    try {
        return write_impl(api, s);
    } catch (...) {  // out of memory while building a message: still report, still never throw
        SafeWriteResult r;
        r.err = ENOMEM;
        return r;
    }
}

}  // namespace suspd::drivers
