// One way through a tick (DESIGN.md): read -> convert -> estimate -> control ->
// supervise -> write -> record. The same object runs in `suspd run` (sleeping to
// deadlines) and `suspd sim` (flat out); it does not know which backend it has.
#pragma once
#include <cstdint>

#include "suspd/control/estimator.hpp"
#include "suspd/control/types.hpp"
#include "suspd/daemon/supervisor.hpp"
#include "suspd/daemon/tick_record.hpp"
#include "suspd/drivers/daq.hpp"
#include "suspd/drivers/units.hpp"

namespace suspd::daemon {

class Tick {
public:
    // \note Not real-time safe. All parts outlive the Tick. `zero` = sensors are
    // zeroed at rest (channel map's zero_samples) before arming is allowed.
    Tick(drivers::Daq& daq, drivers::Units& units, control::StateEstimator& est, Supervisor& sup,
         bool zero);

    // --- called on the loop thread at a tick boundary (real-time safe) ---
    // Arms `c` (IDLE and zeroed only); resets it at the current estimate. False if refused.
    bool arm(control::Controller* c) noexcept;
    void disarm() noexcept;           // ARMED -> IDLE
    bool reset_fault() noexcept;      // FAULT -> IDLE
    void set_controller(control::Controller* c) noexcept { selected_ = c; }  // in IDLE
    control::Controller* controller() const noexcept { return selected_; }
    // Latches FAULT from outside the tick's own checks (e.g. the loop's overrun count).
    void fault(FaultCause c) noexcept;

    // \note Real-time: the whole tick. `overruns` = consecutive overruns seen by the timer.
    const TickRecord& run(std::uint64_t tick, std::int64_t t_ns, std::uint32_t overruns) noexcept;

    LoopState state() const noexcept { return state_; }
    FaultCause last_fault() const noexcept { return last_fault_; }
    std::uint64_t fault_tick() const noexcept { return fault_tick_; }
    bool zeroed() const noexcept { return zeroed_; }
    const TickRecord& record() const noexcept { return rec_; }
    const drivers::Engineering& engineering() const noexcept { return eng_; }
    const control::Estimate& estimate() const noexcept { return est_out_; }

private:
    drivers::Daq& daq_;
    drivers::Units& units_;
    control::StateEstimator& est_;
    Supervisor& sup_;
    control::Controller* selected_ = nullptr;
    LoopState state_ = LoopState::Idle;
    FaultCause last_fault_ = FaultCause::None;
    std::uint64_t fault_tick_ = 0;
    bool zeroed_ = false;
    bool est_started_ = false;
    TickRecord rec_{};
    drivers::RawInputs raw_{};
    drivers::Engineering eng_{};
    control::Estimate est_out_{};
};

}  // namespace suspd::daemon
