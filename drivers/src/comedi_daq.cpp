// ComediDaq: open/close and the real-time side (one instruction list per read, one write).
#include "suspd/drivers/comedi_daq.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>

#include "suspd/drivers/ai_layout.hpp"

namespace suspd::drivers {
namespace {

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
            return head + (err != 0 ? std::strerror(err) : "unknown error") +
                   ". Check that it is a comedi device node";
    }
}

}  // namespace

ComediDaq::ComediDaq(ComediApi api, double control_rate_hz) : api_(api), rate_hz_(control_rate_hz) {
    if (!(std::isfinite(rate_hz_) && rate_hz_ > 0.0))
        throw DaqError("comedi backend: the control rate must be a positive number of Hz");
}

ComediDaq::~ComediDaq() { close(); }

void ComediDaq::open(const ChannelMap& map) {
    close();
    warnings_.clear();
    errno_ = 0;
    device_ = map.device;
    ComediHandle h = api_.open(map.device.c_str());
    if (h == nullptr) throw DaqError(open_error(map.device, api_.last_errno()));
    try {
        // Every check comes before the first write to the card; the valve is touched only
        // once everything succeeded.
        find_subdevices(h, map);
        check_ranges(h, map);
        load_calibration(h, map);
        for (int k = 0; k < 2; ++k) {
            if (!counter_used_[static_cast<std::size_t>(k)]) continue;
            for (Signal s : {Signal::Chassis, Signal::Wheel, Signal::Road}) {
                const PositionChannel& p = *position_channel(map, s);
                if (p.kind == PositionChannel::Kind::Counter && p.counter.counter == k)
                    configure_counter(h, k, to_string(s), p.counter.pfi_a, p.counter.pfi_b, p.counter.pfi_z);
            }
        }
        build_insn_list(map);
    } catch (...) {
        api_.close(h);
        throw;
    }

    const ValveChannel& v = map.valve;
    ao_chan_ = static_cast<unsigned>(v.channel);
    ao_range_ = static_cast<unsigned>(v.range);
    v_min_ = v.v_min;
    v_max_ = v.v_max;
    safe_v_ = v.safe_v;
    max_step_ = v.slew_v_per_s > 0.0 ? v.slew_v_per_s / rate_hz_ : 0.0;
    safe_code_ = valve_code(safe_v_);
    h_ = h;
    open_.store(true, std::memory_order_release);
    if (safe() != Status::Ok) {
        const int err = errno_;
        close_handle();
        throw DaqError("cannot write the safe voltage to AO " + std::to_string(v.channel) + " of " + device_ +
                       ": " + std::strerror(err));
    }
}

void ComediDaq::close_handle() noexcept {
    open_.store(false, std::memory_order_release);
    if (h_ != nullptr) api_.close(h_);
    h_ = nullptr;
}

void ComediDaq::close() noexcept {
    if (!is_open()) return;
    (void)safe();
    close_handle();
}

lsampl_t ComediDaq::valve_code(double volts) const noexcept {
    const double y = ao_poly_.eval(volts);
    if (!(y > 0.0)) return 0;  // also NaN
    const double top = static_cast<double>(ao_maxdata_);
    if (y >= top) return ao_maxdata_;
    return static_cast<lsampl_t>(std::nearbyint(y));
}

Status ComediDaq::read(RawInputs& out) noexcept {
    if (!is_open()) return Status::NotOpen;
    const int n = api_.do_insnlist(h_, &list_);
    if (n < 0) {
        errno_ = api_.last_errno();
        return Status::ReadError;
    }
    if (n < static_cast<int>(list_.n_insns)) return Status::ShortRead;
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    for (std::size_t i = 0; i < out.ai.size(); ++i) out.ai[i] = i < static_cast<std::size_t>(slots_.count) ? ai_data_[i] : 0;
    for (std::size_t k = 0; k < 2; ++k) out.counter[k] = counter_used_[k] ? counter_data_[k] : 0;
    out.t_ns = static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
    return Status::Ok;
}

Status ComediDaq::write(double valve_volts) noexcept {
    if (!is_open()) return Status::NotOpen;
    if (!std::isfinite(valve_volts)) return safe();  // never drive the valve with a non-finite command
    double v = valve_volts < v_min_ ? v_min_ : (valve_volts > v_max_ ? v_max_ : valve_volts);
    if (max_step_ > 0.0) {
        // Slew limit: at most slew_v_per_s / control rate per write.
        if (v > last_v_ + max_step_) v = last_v_ + max_step_;
        if (v < last_v_ - max_step_) v = last_v_ - max_step_;
    }
    if (api_.data_write(h_, static_cast<unsigned>(ao_sub_), ao_chan_, ao_range_, AREF_GROUND, valve_code(v)) < 0) {
        errno_ = api_.last_errno();
        return Status::WriteError;
    }
    last_v_ = v;
    return Status::Ok;
}

Status ComediDaq::safe() noexcept {
    if (!is_open()) return Status::NotOpen;
    if (api_.data_write(h_, static_cast<unsigned>(ao_sub_), ao_chan_, ao_range_, AREF_GROUND, safe_code_) < 0) {
        errno_ = api_.last_errno();
        return Status::WriteError;
    }
    last_v_ = safe_v_;
    return Status::Ok;
}

}  // namespace suspd::drivers
