#include "suspd/realtime/experiment_plan.hpp"

#include "suspd/realtime/road_shaper.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace suspd::daemon {

namespace {

std::uint64_t ticks(double s, double rate_hz) { return static_cast<std::uint64_t>(std::llround(s * rate_hz)); }

std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return b;
}

// The target the sequencer asks for at tick k of the ramp-in/window/ramp-out span (k from 0).
double demand_at(const ExperimentPlan& p, std::uint64_t k) {
    const double t = (static_cast<double>(k) - static_cast<double>(p.ramp_ticks)) / p.rate_hz;
    double w = 1.0;
    if (k < p.ramp_ticks) w = ramp_weight(k, p.ramp_ticks);
    const std::uint64_t out0 = p.ramp_ticks + p.window_ticks;
    if (k >= out0) w = 1.0 - ramp_weight(k - out0, p.ramp_ticks);
    return w * p.road->zr(t);
}

}  // namespace

double ramp_weight(std::uint64_t k, std::uint64_t n) noexcept {
    if (n == 0 || k >= n) return 1.0;
    const double x = static_cast<double>(k) / static_cast<double>(n);
    return 0.5 - 0.5 * std::cos(M_PI * x);
}

std::uint64_t ExperimentPlan::total_ticks() const noexcept {
    return static_cast<std::uint64_t>(segments.size()) * (segment_ticks() + home_cap_ticks);
}

RoadDemand road_demand(const ExperimentPlan& p) {
    RoadDemand d;
    const std::uint64_t n = 2 * p.ramp_ticks + p.window_ticks;
    const double dt = 1.0 / p.rate_hz;
    // Rest before and after: the span starts and ends at 0 (the blends see to that).
    double z_prev2 = 0.0, z_prev = 0.0;
    for (std::uint64_t k = 0; k <= n + 1; ++k) {
        const double z = k < n ? demand_at(p, k) : 0.0;
        d.peak_m = std::max(d.peak_m, std::fabs(z));
        d.peak_velocity = std::max(d.peak_velocity, std::fabs(z - z_prev) / dt);
        if (k >= 1) d.peak_acceleration = std::max(d.peak_acceleration, std::fabs(z - 2.0 * z_prev + z_prev2) / (dt * dt));
        z_prev2 = z_prev;
        z_prev = z;
    }
    return d;
}

ExperimentPlan make_experiment_plan(const config::ExperimentSpec& spec, const drivers::ChannelMap& map,
                                    double rate_hz) {
    const drivers::RoadServoChannel& s = map.road_servo;
    if (!s.enabled)
        throw std::invalid_argument("experiment " + spec.name +
                                    ": the channel map has no road servo (channels.road_servo.enabled is false)");
    if (!(std::isfinite(rate_hz) && rate_hz > 0.0)) throw std::invalid_argument("experiment: the loop rate must be positive");
    if (spec.controllers.empty()) throw std::invalid_argument("experiment " + spec.name + ": no controllers");
    ExperimentPlan p;
    p.name = spec.name;
    p.road_label = spec.road_label;
    p.road = config::make_road(spec.road);
    p.rate_hz = rate_hz;
    for (int r = 1; r <= spec.repetitions; ++r)
        for (control::ControllerKind k : spec.controllers) p.segments.push_back({k, r});
    p.settle_ticks = ticks(spec.settle_s, rate_hz);
    p.ramp_ticks = ticks(spec.ramp_s >= 0.0 ? spec.ramp_s : s.ramp_s, rate_hz);
    p.window_ticks = ticks(spec.duration_s, rate_hz);
    if (p.window_ticks == 0) throw std::invalid_argument("experiment " + spec.name + ": the duration is shorter than a tick");
    p.home_cap_ticks = static_cast<std::uint64_t>(RoadShaper(s, rate_hz).home_ticks());

    // The servo must be able to play the road as written: 1 % margin for the shaper's own
    // rounding, so a profile exactly at a limit passes.
    const RoadDemand d = road_demand(p);
    const std::string who = "experiment " + spec.name + ": the road (" + spec.road_label + ") ";
    if (d.peak_m > s.stroke_m)
        throw std::invalid_argument(who + "reaches " + fmt(d.peak_m) + " m, beyond the road servo's stroke of " +
                                    fmt(s.stroke_m) + " m (channels.road_servo.stroke)");
    if (d.peak_velocity > 1.01 * s.max_velocity)
        throw std::invalid_argument(who + "moves at up to " + fmt(d.peak_velocity) + " m/s, beyond max_velocity " +
                                    fmt(s.max_velocity) + " m/s (channels.road_servo.max_velocity)");
    if (d.peak_acceleration > 1.01 * s.max_acceleration)
        throw std::invalid_argument(who + "accelerates at up to " + fmt(d.peak_acceleration) +
                                    " m/s^2, beyond max_acceleration " + fmt(s.max_acceleration) +
                                    " m/s^2 (channels.road_servo.max_acceleration); a longer ramp or a smoother road helps");
    return p;
}

}  // namespace suspd::daemon
