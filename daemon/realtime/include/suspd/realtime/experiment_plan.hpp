// An experiment as the loop runs it: the file (config::ExperimentSpec) turned into ticks at
// the loop's rate, with its road built and checked against the road servo's limits.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "suspd/config/experiment.hpp"
#include "suspd/control/types.hpp"
#include "suspd/drivers/channel_map.hpp"
#include "suspd/sim/road.hpp"

namespace suspd::daemon {

struct ExperimentSegment {
    control::ControllerKind controller = control::ControllerKind::Passive;
    int rep = 1;  // repetition, from 1
};

// One segment, tick by tick: settle (armed at rest) | ramp in | window (measured) | ramp out |
// home (until the shaper stands at rest, at most home_cap ticks) | disarm.
// The profile's time is 0 at the window's start: the ramp in plays it from -ramp_s with the
// amplitude blended in (a sine arrives already moving, never as a step).
struct ExperimentPlan {
    std::string name, road_label;
    std::shared_ptr<const sim::Road> road;
    std::vector<ExperimentSegment> segments;
    double rate_hz = 1000.0;
    std::uint64_t settle_ticks = 0, ramp_ticks = 0, window_ticks = 0, home_cap_ticks = 0;
    // Planned ticks of one segment up to its home phase, and of the whole experiment (home
    // phases counted at their cap): the denominators of the progress figures.
    std::uint64_t segment_ticks() const noexcept { return settle_ticks + 2 * ramp_ticks + window_ticks; }
    std::uint64_t total_ticks() const noexcept;
};

// The profile's peak position, velocity and acceleration over [-ramp_s, duration_s] with the
// blends applied, sampled at the loop's rate (what the shaper would be asked for).
struct RoadDemand {
    double peak_m = 0.0, peak_velocity = 0.0, peak_acceleration = 0.0;
};

// Raised-cosine blend: 0 at the ramp's start, 1 at its end, with zero slope at both ends.
// \note Real-time.
double ramp_weight(std::uint64_t tick_in_ramp, std::uint64_t ramp_ticks) noexcept;

// \note Not real-time safe. Throws std::invalid_argument naming the cause: no road servo
// in the map, a road the servo cannot play (beyond the stroke, or faster / harder than its
// limits: the command would be clipped and the experiment would not be the one asked for).
ExperimentPlan make_experiment_plan(const config::ExperimentSpec& spec, const drivers::ChannelMap& map,
                                    double rate_hz);
// The demand the plan's road makes on the servo (for make_experiment_plan and its message).
RoadDemand road_demand(const ExperimentPlan& p);

}  // namespace suspd::daemon
