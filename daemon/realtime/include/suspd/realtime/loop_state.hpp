// The loop's state machine and the causes of a latched FAULT: declared and named here,
// recorded in every TickRecord, judged by the supervisor, latched by the tick.
#pragma once
#include <cstdint>

namespace suspd::daemon {

enum class LoopState : std::uint8_t { Idle = 0, Armed = 1, Fault = 2 };

// Why FAULT was latched (0: none). Values are recorded: append, never renumber.
enum class FaultCause : std::uint8_t {
    None = 0,
    Deflection,     // |zs - zu| beyond the configured fraction of the rattle space
    Acceleration,   // |acc| beyond the limit
    NonFinite,      // a reading or estimate is NaN/Inf
    OutOfRange,     // a reading at the converter's rail or outside its plausible band
    StuckSensor,    // a reading unchanged for too long while others move
    DaqError,       // read or write failed
    Overruns,       // N consecutive overruns
    ValveSaturated, // the valve saturated for too long
    Controller,     // the controller reported a non-finite state
    Stall,          // the loop did not run for longer than max_gap_s (a frozen process, a long preemption)
    RoadFollowing,  // the road encoder left the servo's command by more than max_following_error (a stalled or unpowered drive)
};

const char* to_string(LoopState s) noexcept;   // "IDLE", "ARMED", "FAULT"
const char* to_string(FaultCause c) noexcept;  // "deflection", ...

}  // namespace suspd::daemon
