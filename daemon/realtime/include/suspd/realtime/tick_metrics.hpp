// One tick as a sample of the ride metrics (control/metrics.hpp): the one place a record's
// deflection and tyre force are derived, for the report and the live telemetry alike.
#pragma once
#include <cmath>

#include "suspd/control/metrics.hpp"
#include "suspd/realtime/tick_record.hpp"

namespace suspd::daemon {

// kt: tyre stiffness (N/m); load: the static tyre load (ms + mu) g (N), > 0.
// \note Real-time safe.
inline control::MetricsSample tick_metrics_sample(const TickRecord& r, double kt, double load) noexcept {
    control::MetricsSample m;
    m.acc = r.acc;
    m.x1 = r.x_chassis;
    m.deflection = r.x_chassis - r.x_wheel;
    const double free = kt * (r.x_wheel - r.x_road);  // Eq. (4)
    m.tire_force = std::fmin(free, load);             // Eq. (5), lift-off
    m.liftoff = free >= load;
    m.static_load = load;
    m.saturated = r.saturated != 0;
    return m;
}

}  // namespace suspd::daemon
