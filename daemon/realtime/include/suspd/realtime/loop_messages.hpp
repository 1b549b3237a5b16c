// Messages between the real-time loop and the rest of the daemon. Plain data, fixed
// size, passed through SPSC queues: the loop never locks and never waits for anyone.
#pragma once
#include <cstdint>

#include "suspd/control/types.hpp"
#include "suspd/realtime/experiment_sequencer.hpp"
#include "suspd/realtime/histogram.hpp"
#include "suspd/realtime/tick_record.hpp"

namespace suspd::daemon {

// A request, applied by the loop at the next tick boundary.
struct LoopCommand {
    enum class Kind : std::uint8_t { Arm, Disarm, Reset, SelectController, SetGains, StartExperiment, StopExperiment };
    Kind kind = Kind::Arm;
    std::uint64_t id = 0;
    control::ControllerKind controller = control::ControllerKind::SmcNdob;
    control::Gains gains{};
    // StartExperiment: the plan, owned by the sender, which keeps it alive until the loop
    // says the experiment is over (RtLoop::experiment_active() false).
    const ExperimentPlan* plan = nullptr;
};

// An experiment's mark (experiment_marks.hpp), from the loop to whoever records events.
struct LoopMark {
    std::uint64_t tick = 0;
    char text[120] = {};
};

// The loop's answer: whether it took effect, and at which tick.
struct LoopReply {
    std::uint64_t id = 0;
    bool ok = false;
    std::uint64_t tick = 0;
    char error[96] = {};
};

// What the loop publishes about itself, a few times a second.
struct LoopSnapshot {
    std::uint64_t tick = 0;
    LoopState state = LoopState::Idle;
    control::ControllerKind controller = control::ControllerKind::SmcNdob;
    FaultCause fault = FaultCause::None;
    std::uint64_t fault_tick = 0;
    bool zeroed = false;
    LatencyFigures latency{};
    LatencyFigures compute{};
    std::uint64_t overruns = 0;      // wake-ups that followed an overrun
    std::uint64_t missed = 0;        // slots skipped
    std::uint64_t drops = 0;         // telemetry records the queue could not take
    double u_out = 0.0;
    double road_cmd = 0.0;           // m, the road servo's command (0: at rest, or no servo)
    bool road_servo = false;         // the loop commands a road servo
    ExperimentProgress experiment{};
};

}  // namespace suspd::daemon
