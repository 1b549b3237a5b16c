#include "suspd/daemon/supervisor.hpp"

#include <cmath>

namespace suspd::daemon {

void Supervisor::reset() noexcept {
    same_acc_ticks_ = 0;
    saturated_ticks_ = 0;
    daq_errors_ = 0;
}

FaultCause Supervisor::check(const SupervisorInput& in) noexcept {
    // A failed read leaves the inputs stale: nothing else can be judged this tick.
    if (in.daq != drivers::Status::Ok) {
        return ++daq_errors_ >= lim_.max_daq_errors ? FaultCause::DaqError : FaultCause::None;
    }
    daq_errors_ = 0;
    const drivers::Engineering& e = *in.eng;
    const control::Estimate& s = *in.est;
    const double vals[] = {e.x_chassis, e.x_wheel, e.x_road, e.acc, s.x1, s.x2, s.x3, s.x4};
    for (double v : vals)
        if (!std::isfinite(v)) return FaultCause::NonFinite;
    if (!in.controller_ok) return FaultCause::Controller;
    if (!lim_.enabled) return FaultCause::None;

    // A code at either rail means the signal left the converter's range: its value is unknown.
    if (in.raw != nullptr && in.slots != nullptr) {
        for (int i = 0; i < in.slots->count; ++i) {
            const std::uint32_t c = in.raw->ai[static_cast<std::size_t>(i)];
            if (c == 0 || c >= in.slots->maxdata) return FaultCause::OutOfRange;
        }
    }
    if (std::fabs(e.x_chassis) > lim_.position_limit || std::fabs(e.x_wheel) > lim_.position_limit ||
        std::fabs(e.x_road) > lim_.position_limit)
        return FaultCause::OutOfRange;
    if (std::fabs(e.x_chassis - e.x_wheel) > lim_.deflection_frac * lim_.rattle_space)
        return FaultCause::Deflection;
    if (std::fabs(e.acc) > lim_.acc_limit) return FaultCause::Acceleration;
    if (in.consecutive_overruns >= static_cast<std::uint32_t>(lim_.max_consecutive_overruns))
        return FaultCause::Overruns;

    if (in.armed) {
        // A live IEPE accelerometer carries noise: an identical code for this long is a dead chain.
        if (in.raw != nullptr && in.slots != nullptr) {
            for (int i = 0; i < in.slots->count; ++i) {
                if (in.slots->signal[static_cast<std::size_t>(i)] != drivers::AiSlots::Signal::Accel) continue;
                const std::uint32_t c = in.raw->ai[static_cast<std::size_t>(i)];
                same_acc_ticks_ = (c == last_acc_code_) ? same_acc_ticks_ + 1 : 0;
                last_acc_code_ = c;
            }
            if (lim_.stuck_ticks > 0 && same_acc_ticks_ >= lim_.stuck_ticks) return FaultCause::StuckSensor;
        }
        saturated_ticks_ = in.saturated ? saturated_ticks_ + 1 : 0;
        if (lim_.max_saturated_ticks > 0 && saturated_ticks_ >= lim_.max_saturated_ticks)
            return FaultCause::ValveSaturated;
    } else {
        same_acc_ticks_ = 0;
        saturated_ticks_ = 0;
    }
    return FaultCause::None;
}

const char* to_string(LoopState s) noexcept {
    switch (s) {
        case LoopState::Idle: return "IDLE";
        case LoopState::Armed: return "ARMED";
        case LoopState::Fault: return "FAULT";
    }
    return "?";
}

const char* to_string(FaultCause c) noexcept {
    switch (c) {
        case FaultCause::None: return "none";
        case FaultCause::Deflection: return "deflection";
        case FaultCause::Acceleration: return "acceleration";
        case FaultCause::NonFinite: return "non_finite";
        case FaultCause::OutOfRange: return "out_of_range";
        case FaultCause::StuckSensor: return "stuck_sensor";
        case FaultCause::DaqError: return "daq_error";
        case FaultCause::Overruns: return "overruns";
        case FaultCause::ValveSaturated: return "valve_saturated";
        case FaultCause::Controller: return "controller";
    }
    return "?";
}

}  // namespace suspd::daemon
