#include "suspd/drivers/valve_stage.hpp"

#include <cmath>

#include "suspd/drivers/daq.hpp"

namespace suspd::drivers {

ValveStage::ValveStage(const ValveChannel& v, double control_rate_hz)
    : v_min_(v.v_min), v_max_(v.v_max), safe_v_(v.safe_v) {
    if (!(std::isfinite(control_rate_hz) && control_rate_hz > 0.0))
        throw DaqError("valve: the control rate must be a positive number of Hz");
    max_step_ = v.slew_v_per_s > 0.0 ? v.slew_v_per_s / control_rate_hz : 0.0;
}

double ValveStage::command(double volts) noexcept {
    clamped_ = false;
    if (!std::isfinite(volts)) return safe_v_;  // never drive the valve with a non-finite command
    clamped_ = volts < v_min_ || volts > v_max_;
    double v = volts < v_min_ ? v_min_ : (volts > v_max_ ? v_max_ : volts);
    if (max_step_ > 0.0) {
        // Slew limit: at most slew_v_per_s / control rate per write.
        if (v > last_ + max_step_) v = last_ + max_step_;
        if (v < last_ - max_step_) v = last_ - max_step_;
    }
    return v;
}

}  // namespace suspd::drivers
