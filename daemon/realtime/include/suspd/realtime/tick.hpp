// One way through a tick (DESIGN.md): read -> convert -> estimate -> control ->
// supervise -> write -> record. The same object runs in `suspd run` (sleeping to
// deadlines) and `suspd sim` (flat out); it does not know which backend it has.
#pragma once
#include <cstdint>

#include "suspd/control/estimator.hpp"
#include "suspd/control/types.hpp"
#include "suspd/drivers/daq.hpp"
#include "suspd/drivers/units.hpp"
#include "suspd/realtime/road_shaper.hpp"
#include "suspd/realtime/supervisor.hpp"
#include "suspd/realtime/tick_record.hpp"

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
    // The controller that arming drives. The tick holds the one selection in force.
    void set_controller(control::Controller* c) noexcept { selected_ = c; }
    control::Controller* controller() const noexcept { return selected_; }
    // FAULT with `cause`: this tick's write (or the next tick's, when called between
    // ticks) is the safe voltage. The first cause is kept; later ones change nothing.
    // Every fault path goes through here.
    void latch(FaultCause cause) noexcept;
    // The road servo's shaper (null: no servo; the road is not commanded). Set once, before
    // the first tick.
    void set_road(RoadShaper* r) noexcept { road_ = r; }
    // Where the road plate should be (m from rest), while ARMED; the shaper limits it. IDLE
    // and FAULT always ask for rest: the plate ramps home. \note Real-time.
    void set_road_target(double m) noexcept { road_target_ = m; }
    const RoadShaper* road() const noexcept { return road_; }

    // \note Real-time: the whole tick. `overruns` = consecutive overruns seen by the timer,
    // `missed` = slots skipped just before this tick (0 offline and when on time).
    const TickRecord& run(std::uint64_t tick, std::int64_t t_ns, std::uint32_t overruns,
                          std::uint32_t missed = 0) noexcept;

    LoopState state() const noexcept { return state_; }
    FaultCause last_fault() const noexcept { return last_fault_; }
    std::uint64_t fault_tick() const noexcept { return fault_tick_; }
    bool zeroed() const noexcept { return zeroed_; }
    const TickRecord& record() const noexcept { return rec_; }
    const drivers::Engineering& engineering() const noexcept { return eng_; }
    const control::Estimate& estimate() const noexcept { return est_out_; }

private:
    void after_gap(std::uint32_t missed) noexcept;         // a long gap: FAULT or a fresh estimator
    drivers::Status read_inputs() noexcept;                // read, convert, zero
    void estimate(drivers::Status st) noexcept;            // Kalman update on zeroed values
    control::ControlOutput control(bool& ok) noexcept;     // the armed controller, if any
    void supervise(drivers::Status st, const control::ControlOutput& out, bool ok) noexcept;
    void write(const control::ControlOutput& out) noexcept;

    drivers::Daq& daq_;
    drivers::Units& units_;
    control::StateEstimator& est_;
    Supervisor& sup_;
    control::Controller* selected_ = nullptr;
    RoadShaper* road_ = nullptr;
    double road_target_ = 0.0;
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
