#include "suspd/realtime/road_shaper.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace suspd::daemon {

namespace {
bool positive(double x) { return std::isfinite(x) && x > 0.0; }
}  // namespace

RoadShaper::RoadShaper(const drivers::RoadServoChannel& s, double rate_hz)
    : stroke_(s.stroke_m), vmax_(s.max_velocity), amax_(s.max_acceleration), dt_(1.0 / rate_hz) {
    if (!positive(rate_hz) || !positive(stroke_) || !positive(vmax_) || !positive(amax_))
        throw std::invalid_argument("road servo: stroke, max_velocity, max_acceleration and the rate must be positive");
    // The targets' margin inside the stroke (step) must leave a stroke.
    if (8.0 * amax_ * dt_ * dt_ >= stroke_)
        throw std::invalid_argument("road servo: max_acceleration is too large for the stroke at this loop rate "
                                    "(one tick's acceleration step is a sizeable part of the stroke)");
}

void RoadShaper::hold(double p) noexcept {
    p_ = std::isfinite(p) ? std::clamp(p, -stroke_, stroke_) : p_;
    v_ = 0.0;
    last_target_ = p_;
    last_v_target_ = 0.0;
}

double RoadShaper::stop_speed(double distance) const noexcept {
    return amax_ * (std::sqrt(0.25 * dt_ * dt_ + 2.0 * distance / amax_) - 0.5 * dt_);
}

long RoadShaper::home_ticks() const noexcept {
    // Brake from full speed, cross the whole travel (2 strokes) at full speed, brake again.
    const double t = 2.0 * vmax_ / amax_ + 2.0 * stroke_ / vmax_;
    return static_cast<long>(std::ceil(t / dt_)) + 2;
}

double RoadShaper::step(double target) noexcept {
    // Targets stay a few acceleration steps inside the stroke: the braking below lands within
    // one such step of its target, so the hard limit further down is never what stops it.
    const double margin = 4.0 * amax_ * dt_ * dt_;
    const double r = std::isfinite(target) ? std::clamp(target, -(stroke_ - margin), stroke_ - margin) : 0.0;
    // The target's own velocity, so a moving profile is followed without lag (its last step
    // is this tick's motion when the plate is on it).
    // A jump of the target is no velocity: only a change the plate could follow (at most
    // twice amax*dt from the last one) is fed forward, so a step is approached by braking alone.
    double v_target = std::clamp((r - last_target_) / dt_, -vmax_, vmax_);
    if (std::fabs(v_target - last_v_target_) > 2.0 * amax_ * dt_) v_target = 0.0;
    last_target_ = r;
    last_v_target_ = v_target;
    // What is left to close once this tick has moved with the target, at no more than the
    // speed from which the plate still stops on it.
    const double x = r - p_ - v_target * dt_;
    const double v_close = std::copysign(std::min(stop_speed(std::fabs(x)), std::fabs(x) / dt_), x);
    double v_want = std::clamp(v_target + v_close, -vmax_, vmax_);
    // Never faster than can stop at the end of the stroke (the feed-forward alone could be).
    // stop_speed's distance is exact for whole numbers of amax*dt steps; in between the real
    // braking takes up to amax*dt^2/8 more, which the stroke does not have to spare.
    const double slack = 0.125 * amax_ * dt_ * dt_;
    if (v_want > 0.0) v_want = std::min(v_want, stop_speed(std::max(0.0, stroke_ - p_ - slack)));
    if (v_want < 0.0) v_want = std::max(v_want, -stop_speed(std::max(0.0, stroke_ + p_ - slack)));
    const double dv = std::clamp(v_want - v_, -amax_ * dt_, amax_ * dt_);
    double v = v_ + dv;
    double p = p_ + v * dt_;
    if (std::fabs(p) > stroke_) {  // not reached from a clamped target; the hard limit stays
        p = std::copysign(stroke_, p);
        v = (p - p_) / dt_;
    }
    // Settle exactly on rest (the at_rest() test), once closer than rounding.
    if (r == 0.0 && std::fabs(p) < 1e-12 && std::fabs(v) < amax_ * dt_ * 1e-6) {
        p = 0.0;
        v = 0.0;
    }
    p_ = p;
    v_ = v;
    return p_;
}

}  // namespace suspd::daemon
