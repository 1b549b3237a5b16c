#include "suspd/realtime/supervisor.hpp"

#include <algorithm>
#include <cmath>

namespace suspd::daemon {

namespace {
// A duration in whole ticks at `rate_hz`, at least one tick unless the duration is 0 (off).
long ticks_of(double seconds, double rate_hz) noexcept {
    if (!(seconds > 0.0)) return 0;
    const double n = std::ceil(seconds * rate_hz - 1e-9);
    return n < 1.0 ? 1 : (n > 2e9 ? 2000000000L : static_cast<long>(n));
}
}  // namespace

Supervisor::Supervisor(const SupervisorLimits& l, double rate_hz) noexcept
    : lim_(l),
      stuck_ticks_(static_cast<int>(ticks_of(l.stuck_s, rate_hz))),
      saturated_limit_ticks_(static_cast<int>(ticks_of(l.max_saturated_s, rate_hz))),
      // A gap of m missed slots lasted (m + 1) periods between two ticks.
      gap_ticks_(static_cast<std::uint32_t>(std::max(1L, ticks_of(l.max_gap_s, rate_hz) - 1))) {}

FaultCause Supervisor::check_gap(std::uint32_t missed, bool armed) noexcept {
    return armed && long_gap(missed) ? FaultCause::Stall : FaultCause::None;
}

void Supervisor::set_road_servo(const drivers::RoadServoChannel& s, double rate_hz) noexcept {
    const long n = ticks_of(s.following_error_s, rate_hz);
    follow_limit_ = s.enabled && n > 0 && s.max_following_error > 0.0 ? s.max_following_error : 0.0;
    follow_limit_ticks_ = static_cast<int>(n);
    follow_lag_s_ = std::isfinite(s.lag_s) && s.lag_s > 0.0 ? s.lag_s : 0.0;
    follow_ticks_ = 0;
}

void Supervisor::reset() noexcept {
    follow_ticks_ = 0;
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
    // A drive that is stalled, jammed or unpowered leaves the plate behind its command. A
    // healthy one lags a moving command by about lag_s (2 zeta / wn for a second-order
    // position loop), so the allowance grows with the command's speed, and only an error
    // held this long counts. Judged even with the limits off: it is the drive's protection.
    if (in.road_servo && follow_limit_ > 0.0) {
        const double allowed = follow_limit_ + follow_lag_s_ * std::fabs(in.road_velocity);
        follow_ticks_ = std::fabs(e.x_road - in.road_cmd) > allowed ? follow_ticks_ + 1 : 0;
        if (follow_ticks_ >= follow_limit_ticks_) return FaultCause::RoadFollowing;
    }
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
            if (stuck_ticks_ > 0 && same_acc_ticks_ >= stuck_ticks_) return FaultCause::StuckSensor;
        }
        saturated_ticks_ = in.saturated ? saturated_ticks_ + 1 : 0;
        if (saturated_limit_ticks_ > 0 && saturated_ticks_ >= saturated_limit_ticks_)
            return FaultCause::ValveSaturated;
    } else {
        same_acc_ticks_ = 0;
        saturated_ticks_ = 0;
    }
    return FaultCause::None;
}

}  // namespace suspd::daemon
