// The safety supervisor: runs inside the tick, before the write (DESIGN.md). Any
// violation latches FAULT and the safe voltage in the same tick, with its cause.
#pragma once
#include <cstdint>

#include "suspd/config/supervisor_limits.hpp"
#include "suspd/control/estimator.hpp"
#include "suspd/realtime/tick_record.hpp"
#include "suspd/drivers/daq.hpp"
#include "suspd/drivers/units.hpp"

namespace suspd::daemon {

using SupervisorLimits = config::SupervisorLimits;

// What the supervisor looks at in one tick.
struct SupervisorInput {
    drivers::Status daq = drivers::Status::Ok;
    const drivers::RawInputs* raw = nullptr;
    const drivers::AiSlots* slots = nullptr;
    const drivers::Engineering* eng = nullptr;
    const control::Estimate* est = nullptr;
    bool armed = false;
    bool controller_ok = true;
    bool saturated = false;
    std::uint32_t consecutive_overruns = 0;
    bool road_servo = false;    // a road servo is wired: judge its following error
    double road_cmd = 0.0;      // m, the command the servo has been following (last tick's)
    double road_velocity = 0.0; // m/s, that command's rate (the drive lags it by road_servo.lag_s)
};

class Supervisor {
public:
    // The limits' durations become tick counts at `rate_hz`.
    Supervisor(const SupervisorLimits& l, double rate_hz) noexcept;
    // \note Real-time: part of the loop tick. Returns the first violated limit, or None.
    FaultCause check(const SupervisorInput& in) noexcept;
    // \note Real-time. Before the tick computes anything: `missed` slots went by since the
    // last tick. While armed, a gap beyond max_gap_s is a Stall (the valve held one voltage
    // and the observer's state went stale meanwhile); long_gap() says whether it was one.
    FaultCause check_gap(std::uint32_t missed, bool armed) noexcept;
    bool long_gap(std::uint32_t missed) const noexcept { return missed >= gap_ticks_; }
    void reset() noexcept;
    const SupervisorLimits& limits() const noexcept { return lim_; }
    // The road servo's following-error limit (channels.road_servo); off until called.
    void set_road_servo(const drivers::RoadServoChannel& s, double rate_hz) noexcept;

private:
    SupervisorLimits lim_;
    int stuck_ticks_, saturated_limit_ticks_;
    std::uint32_t gap_ticks_;
    std::uint32_t last_acc_code_ = 0;
    int same_acc_ticks_ = 0;
    int saturated_ticks_ = 0;
    int daq_errors_ = 0;
    double follow_limit_ = 0.0;  // m; 0: not judged
    double follow_lag_s_ = 0.0;  // s, the drive's lag behind a moving command
    int follow_limit_ticks_ = 0, follow_ticks_ = 0;
};

}  // namespace suspd::daemon
