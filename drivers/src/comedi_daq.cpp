// ComediDaq: open/close and the real-time side (one instruction list per read, one write of
// the outputs).
#include "suspd/drivers/comedi_daq.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>

#include "comedi_common.hpp"
#include "suspd/drivers/ai_layout.hpp"

namespace suspd::drivers {

ComediDaq::ComediDaq(ComediApi api, double control_rate_hz) : api_(api), rate_hz_(control_rate_hz) {
    if (!(std::isfinite(rate_hz_) && rate_hz_ > 0.0))
        throw DaqError("comedi backend: the control rate must be a positive number of Hz");
    locked_.reserve(5);  // AI, AO, two counters, PFI
}

ComediDaq::~ComediDaq() { close(); }

void ComediDaq::open(const ChannelMap& map) {
    close();
    warnings_.clear();
    locked_.clear();
    errno_ = 0;
    servo_ = false;
    device_ = map.device;
    ComediHandle h = api_.open(map.device.c_str());
    if (h == nullptr) throw DaqError(detail::open_error(map.device, api_.last_errno()));
    try {
        // Queries only, then the locks: no instruction reaches the card (no counter reset,
        // no valve write) before this process holds every subdevice it uses.
        find_subdevices(h, map);
        lock_subdevices(h, map);
        check_ranges(h, map);
        load_calibration(h, map);
        for (int k = 0; k < 2; ++k) {
            if (!counter_used_[static_cast<std::size_t>(k)]) continue;
            for (Signal s : {Signal::Chassis, Signal::Wheel, Signal::Road}) {
                const PositionChannel& p = *position_channel(map, s);
                if (p.kind == PositionChannel::Kind::Counter && p.counter.counter == k)
                    configure_counter(h, k, to_string(s), p.counter.pfi_a, p.counter.pfi_b);
            }
        }
        build_insn_list(map);
        valve_ = ValveStage(map.valve, rate_hz_);
        road_ = RoadStage(map.road_servo);
    } catch (...) {
        unlock_and_close(h);
        throw;
    }

    ao_chan_ = static_cast<unsigned>(map.valve.channel);
    ao_range_ = static_cast<unsigned>(map.valve.range);
    safe_code_ = valve_code(valve_.safe_v());
    servo_ = map.road_servo.enabled;
    road_chan_ = static_cast<unsigned>(map.road_servo.channel);
    road_range_ = static_cast<unsigned>(map.road_servo.range);
    h_ = h;
    open_.store(true, std::memory_order_release);
    if (safe() != Status::Ok) {
        const int err = errno_;
        close_handle();
        throw DaqError("cannot write the safe voltage to AO " + std::to_string(map.valve.channel) + " of " + device_ +
                       ": " + std::strerror(err));
    }
    // The road's rest position, once: from here on the DAC holds what the loop commands, and
    // every later move is a ramp the loop plans.
    if (servo_ && api_.data_write(h_, static_cast<unsigned>(ao_sub_), road_chan_, road_range_, AREF_GROUND,
                                  road_code(0.0)) < 0) {
        const int err = api_.last_errno();
        close_handle();
        throw DaqError("cannot write the road servo's rest position to AO " + std::to_string(map.road_servo.channel) +
                       " of " + device_ + ": " + detail::errno_text(err));
    }
}

void ComediDaq::unlock_and_close(ComediHandle h) noexcept {
    // comedi_close would release the locks too; unlocking says so explicitly.
    for (auto it = locked_.rbegin(); it != locked_.rend(); ++it) (void)api_.unlock(h, static_cast<unsigned>(*it));
    locked_.clear();
    (void)api_.close(h);
}

void ComediDaq::close_handle() noexcept {
    open_.store(false, std::memory_order_release);
    if (h_ != nullptr) unlock_and_close(h_);
    h_ = nullptr;
}

void ComediDaq::close() noexcept {
    if (!is_open()) return;
    (void)safe();
    close_handle();
}

lsampl_t ComediDaq::valve_code(double volts) const noexcept {
    return detail::volts_to_code(ao_poly_, volts, ao_maxdata_);
}

lsampl_t ComediDaq::road_code(double road_m) const noexcept {
    return detail::volts_to_code(road_poly_, road_.volts(road_m), road_maxdata_);
}

Status ComediDaq::read(RawInputs& out) noexcept {
    if (!is_open()) return Status::NotOpen;
    const int n = api_.do_insnlist(h_, &list_);
    if (n < 0) {
        // comedi_do_insnlist returns -errno of the first failing instruction.
        errno_ = api_.last_errno();
        return errno_ == ETIME ? Status::Timeout : Status::ReadError;
    }
    if (n < static_cast<int>(list_.n_insns)) {  // not seen in practice; never hand over half a tick
        errno_ = EIO;
        return Status::ReadError;
    }
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    for (std::size_t i = 0; i < out.ai.size(); ++i) out.ai[i] = i < static_cast<std::size_t>(slots_.count) ? ai_data_[i] : 0;
    for (std::size_t k = 0; k < 2; ++k) out.counter[k] = counter_used_[k] ? counter_data_[k] : 0;
    out.t_ns = static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
    return Status::Ok;
}

Status ComediDaq::write(double valve_volts) noexcept {
    if (!is_open()) return Status::NotOpen;
    const double v = valve_.command(valve_volts);  // non-finite -> the safe voltage (its code: safe_code_)
    if (api_.data_write(h_, static_cast<unsigned>(ao_sub_), ao_chan_, ao_range_, AREF_GROUND, valve_code(v)) < 0) {
        errno_ = api_.last_errno();
        return Status::WriteError;
    }
    valve_.written(v);
    return Status::Ok;
}

Status ComediDaq::write_outputs(double valve_volts, double road_m) noexcept {
    if (!is_open()) return Status::NotOpen;
    if (!servo_) return write(valve_volts);
    const double v = valve_.command(valve_volts);  // as write(): non-finite -> the safe voltage
    const double z = road_.command(road_m);        // clamped to the stroke, non-finite -> the last
    out_data_[0] = valve_code(v);
    out_data_[1] = road_code(z);
    // Both writes in one ioctl: a tick stays at two (the read list and this).
    const int n = api_.do_insnlist(h_, &out_list_);
    if (n < 0) {
        errno_ = api_.last_errno();
        return Status::WriteError;
    }
    if (n < static_cast<int>(out_list_.n_insns)) {  // not seen in practice
        errno_ = EIO;
        return Status::WriteError;
    }
    valve_.written(v);
    road_.written(z);
    return Status::Ok;
}

Status ComediDaq::safe() noexcept {
    if (!is_open()) return Status::NotOpen;
    const double v = valve_.safe();
    if (api_.data_write(h_, static_cast<unsigned>(ao_sub_), ao_chan_, ao_range_, AREF_GROUND, safe_code_) < 0) {
        errno_ = api_.last_errno();
        return Status::WriteError;
    }
    valve_.written(v);
    return Status::Ok;
}

}  // namespace suspd::drivers
