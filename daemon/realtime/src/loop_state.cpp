#include "suspd/realtime/loop_state.hpp"

namespace suspd::daemon {

const char* to_string(LoopState s) noexcept {
    switch (s) {
        case LoopState::Idle: return "IDLE";
        case LoopState::Armed: return "ARMED";
        case LoopState::Fault: return "FAULT";
    }
    return "?";
}

const char* to_string(FaultCause c) noexcept {
    switch (c) {
        case FaultCause::None: return "none";
        case FaultCause::Deflection: return "deflection";
        case FaultCause::Acceleration: return "acceleration";
        case FaultCause::NonFinite: return "non_finite";
        case FaultCause::OutOfRange: return "out_of_range";
        case FaultCause::StuckSensor: return "stuck_sensor";
        case FaultCause::DaqError: return "daq_error";
        case FaultCause::Overruns: return "overruns";
        case FaultCause::ValveSaturated: return "valve_saturated";
        case FaultCause::Controller: return "controller";
        case FaultCause::Stall: return "stall";
        case FaultCause::RoadFollowing: return "road_following";
    }
    return "?";
}

}  // namespace suspd::daemon
