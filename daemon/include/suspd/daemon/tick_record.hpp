// One tick as the recording holds it: the single definition shared by the loop,
// the recorder, replay and report. Plain data, fixed size, trivially copyable.
#pragma once
#include <cstdint>
#include <type_traits>

namespace suspd::daemon {

enum class LoopState : std::uint8_t { Idle = 0, Armed = 1, Fault = 2 };

// Why the supervisor latched FAULT (0: none).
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
};
const char* to_string(LoopState s) noexcept;
const char* to_string(FaultCause c) noexcept;

struct TickRecord {
    std::uint64_t tick = 0;
    std::int64_t t_ns = 0;             // CLOCK_MONOTONIC of the tick's deadline (or sim time)
    std::uint32_t counter[2] = {0, 0}; // raw counter registers
    std::uint32_t ai[4] = {0, 0, 0, 0};// raw ADC codes (AiSlots order)
    double x_chassis = 0, x_wheel = 0, x_road = 0, acc = 0;  // engineering units (m, m/s^2)
    double x1 = 0, x2 = 0, x3 = 0, x4 = 0;                   // estimates
    double d1hat = 0, d2hat = 0, S = 0;
    double u_cmd = 0;                  // V, controller's (clamped) command
    double u_out = 0;                  // V, what was written to the valve this tick
    float latency_us = 0;              // wake-up latency
    float compute_us = 0;              // read -> write
    LoopState state = LoopState::Idle;
    std::uint8_t controller = 0;       // control::ControllerKind
    FaultCause fault = FaultCause::None;
    std::uint8_t daq_status = 0;       // drivers::Status
    std::uint32_t overruns = 0;        // missed slots before this tick
};
static_assert(std::is_trivially_copyable_v<TickRecord>);

}  // namespace suspd::daemon
