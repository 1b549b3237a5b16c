// The last word on every road command before it reaches the servo: the plate's stroke, its
// velocity and its acceleration limits (channels.road_servo), at every tick. Whatever it is
// asked for — a profile, a step, a NaN, the rest position after a FAULT — the command it
// gives moves at most max_velocity and changes its velocity by at most max_acceleration * dt
// per tick, and never leaves +-stroke. Asked for rest, it brings the plate there on a
// trapezoidal velocity profile: that is the ramp home on stop, disarm and FAULT.
#pragma once

#include "suspd/drivers/channel_map.hpp"

namespace suspd::daemon {

class RoadShaper {
public:
    // \note Not real-time safe. Throws std::invalid_argument unless the limits are positive
    // and finite and rate_hz > 0.
    RoadShaper(const drivers::RoadServoChannel& servo, double rate_hz);

    // \note Real-time. One tick: the command (m from rest) for a wanted position `target`.
    // A non-finite target counts as rest. The target is first clamped to the stroke.
    double step(double target) noexcept;
    // \note Real-time. At rest, standing (the state open() leaves the plate in).
    void reset() noexcept { hold(0.0); }
    // \note Real-time. Standing at `p` (m): what the card holds after a write that failed
    // (the shaper had moved on, the DAC had not), so the next command starts from there.
    void hold(double p) noexcept;

    double position() const noexcept { return p_; }  // m, the last command
    double velocity() const noexcept { return v_; }  // m/s, its rate over the last tick
    bool at_rest() const noexcept { return p_ == 0.0 && v_ == 0.0; }
    // Ticks the worst ramp home takes (from the stroke's end at full speed), for a caller that
    // must wait for it; with one tick's margin.
    long home_ticks() const noexcept;
    double stroke() const noexcept { return stroke_; }
    double max_velocity() const noexcept { return vmax_; }
    double max_acceleration() const noexcept { return amax_; }
    double dt() const noexcept { return dt_; }

private:
    // The largest speed from which the plate still stops within `distance`, braking by
    // amax*dt per tick: d = v^2/(2a) + v dt/2 solved for v (the discrete braking law, so the
    // command does not overshoot by a tick's worth).
    double stop_speed(double distance) const noexcept;

    double stroke_, vmax_, amax_, dt_;
    double p_ = 0.0, v_ = 0.0, last_target_ = 0.0, last_v_target_ = 0.0;
};

}  // namespace suspd::daemon
