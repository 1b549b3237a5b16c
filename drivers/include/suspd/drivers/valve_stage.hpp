// The valve output stage every backend shares: a non-finite command becomes the safe
// voltage, the rest is clamped to the valve's range and slew-limited per control period.
// The backend converts the result, writes it, and reports back what it actually wrote.
#pragma once

#include "suspd/drivers/channel_map.hpp"

namespace suspd::drivers {

class ValveStage {
public:
    // The default stage: 0-10 V, safe 0 V, no slew limit.
    ValveStage() noexcept = default;
    // \note Not real-time safe. `control_rate_hz` turns the valve's slew limit (V/s) into a
    // step per write; throws DaqError unless it is a positive, finite number of Hz.
    ValveStage(const ValveChannel& v, double control_rate_hz);

    // \note Real-time: the voltage to write for a command. Non-finite -> safe_v() (not
    // slew-limited, never a garbage code); else clamped to [v_min, v_max], then at most one
    // step away from last(). Does not change last(): call written() once the write succeeded.
    double command(double volts) noexcept;
    // \note Real-time: the safe voltage as a command (clears clamped(); not slew-limited).
    double safe() noexcept {
        clamped_ = false;
        return safe_v_;
    }
    // \note Real-time: records the voltage actually written (for the next slew step).
    void written(double v) noexcept { last_ = v; }

    double safe_v() const noexcept { return safe_v_; }
    // The voltage last written (what the valve is being driven with).
    double last() const noexcept { return last_; }
    // The last command lay outside [v_min, v_max]: the valve saturated (false for a
    // non-finite command, which goes to safe).
    bool clamped() const noexcept { return clamped_; }
    double v_min() const noexcept { return v_min_; }
    double v_max() const noexcept { return v_max_; }
    // V per write, 0 for no slew limit.
    double max_step() const noexcept { return max_step_; }

private:
    double v_min_ = 0.0, v_max_ = 10.0, safe_v_ = 0.0, max_step_ = 0.0;
    double last_ = 0.0;
    bool clamped_ = false;
};

}  // namespace suspd::drivers
