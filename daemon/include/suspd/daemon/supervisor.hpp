// The safety supervisor: runs inside the tick, before the write (DESIGN.md). Any
// violation latches FAULT and the safe voltage in the same tick, with its cause.
#pragma once
#include <cstdint>

#include "suspd/config/supervisor_limits.hpp"
#include "suspd/control/estimator.hpp"
#include "suspd/daemon/tick_record.hpp"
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
