// Runs an experiment inside the loop, tick by tick: selects and arms each segment's
// controller, plays the road through the tick's road target, marks every boundary, and
// stops at once — road home, valve safe — on a FAULT, a disarm or a stop request.
// The same object runs in the daemon's loop (suspctl experiment start) and flat out
// (suspd experiment --backend sim): the caller only says which tick it is.
#pragma once
#include <cstdint>

#include "suspd/control/types.hpp"
#include "suspd/realtime/experiment_marks.hpp"
#include "suspd/realtime/experiment_plan.hpp"
#include "suspd/realtime/loop_state.hpp"
#include "suspd/realtime/pipeline.hpp"

namespace suspd::daemon {

enum class ExperimentPhase : std::uint8_t { Idle, Settle, RampIn, Window, RampOut, Home, Between };
const char* to_string(ExperimentPhase p) noexcept;  // "idle", "settle", "ramp-in", "window", ...

// What status shows. Plain data: copied into the loop's snapshots.
struct ExperimentProgress {
    bool active = false;
    int segment = 0, segments = 0;   // the current one, from 1
    int rep = 0;
    control::ControllerKind controller = control::ControllerKind::Passive;
    ExperimentPhase phase = ExperimentPhase::Idle;
    double phase_fraction = 0.0;     // of the current phase (home: of its cap)
    double fraction = 0.0;           // of the whole experiment (planned ticks)
    std::uint64_t start_tick = 0;
    // The last experiment's end, once one has ended (reason empty before).
    const char* end_reason = "";     // "done", "stopped", "disarmed", "fault", "refused"
    FaultCause end_fault = FaultCause::None;
    int end_segment = 0;
    std::uint64_t end_tick = 0;
    std::uint64_t runs = 0;          // experiments started so far
};

class ExperimentSequencer {
public:
    // Receives each mark's text (experiment_marks.hpp) with the tick it belongs to.
    using MarkSink = void (*)(void* ctx, std::uint64_t tick, const char* text);
    void set_mark_sink(MarkSink f, void* ctx) noexcept {
        sink_ = f;
        sink_ctx_ = ctx;
    }

    // \note Real-time. Starts `plan` (which must outlive the run: until active() is false)
    // at tick `now`; the first segment arms at the first before_tick (the same tick, in both
    // callers). nullptr, or why not.
    const char* start(const ExperimentPlan* plan, Pipeline& pipe, std::uint64_t now) noexcept;
    // \note Real-time. The next before_tick ends the experiment with `reason` ("stopped";
    // "disarmed" for an operator's disarm, which may land between two segments). `reason`
    // must be a string literal.
    void request_stop(const char* reason = "stopped") noexcept {
        stop_ = true;
        stop_reason_ = reason;
    }
    // \note Real-time. Call before each tick's run(): transitions, marks, the road target.
    void before_tick(Pipeline& pipe, std::uint64_t tick) noexcept;

    bool active() const noexcept { return plan_ != nullptr; }
    const ExperimentProgress& progress() const noexcept { return prog_; }

private:
    void mark(std::uint64_t tick, const MarkView& m) noexcept;
    void begin_segment(Pipeline& pipe, std::uint64_t tick) noexcept;
    void end(Pipeline& pipe, std::uint64_t tick, const char* reason, FaultCause fault) noexcept;
    void enter(ExperimentPhase p) noexcept;
    double target(std::uint64_t j) const noexcept;  // the road's position at tick j of the phase
    void update_progress() noexcept;

    const ExperimentPlan* plan_ = nullptr;
    MarkSink sink_ = nullptr;
    void* sink_ctx_ = nullptr;
    bool stop_ = false;
    const char* stop_reason_ = "stopped";
    bool armed_phase_ = false;  // the segment's controller is armed (settle .. home)
    std::size_t seg_ = 0;       // index into plan_->segments
    std::uint64_t j_ = 0;       // ticks already spent in the current phase
    std::uint64_t done_ticks_ = 0;  // planned ticks of the segments already finished
    ExperimentProgress prog_{};
};

}  // namespace suspd::daemon
