// The safety supervisor: runs inside the tick, before the write (DESIGN.md). Any
// violation latches FAULT and the safe voltage in the same tick, with its cause.
#pragma once
#include <cstdint>

#include "suspd/control/estimator.hpp"
#include "suspd/daemon/tick_record.hpp"
#include "suspd/drivers/daq.hpp"
#include "suspd/drivers/units.hpp"

namespace suspd::daemon {

struct SupervisorLimits {
    bool enabled = true;               // false: only non-finite values and DAQ errors fault
    double rattle_space = 0.04;        // m, xR
    double deflection_frac = 0.9;      // fault beyond this fraction of xR
    double acc_limit = 40.0;           // m/s^2
    double position_limit = 0.1;       // m, plausible band of every position
    int stuck_ticks = 500;             // identical raw accelerometer code this long while armed
    int max_consecutive_overruns = 10;
    int max_saturated_ticks = 2000;    // valve at a rail this long while armed
    int max_daq_errors = 1;            // consecutive DAQ errors tolerated (1: the first faults)
};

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
};

class Supervisor {
public:
    explicit Supervisor(const SupervisorLimits& l) noexcept : lim_(l) {}
    // \note Real-time: part of the loop tick. Returns the first violated limit, or None.
    FaultCause check(const SupervisorInput& in) noexcept;
    void reset() noexcept;
    const SupervisorLimits& limits() const noexcept { return lim_; }
    void set_limits(const SupervisorLimits& l) noexcept { lim_ = l; }

private:
    SupervisorLimits lim_;
    std::uint32_t last_acc_code_ = 0;
    int same_acc_ticks_ = 0;
    int saturated_ticks_ = 0;
    int daq_errors_ = 0;
};

}  // namespace suspd::daemon
