// One tick as the recording holds it: the single definition shared by the loop,
// the recorder, replay and report. Plain data, fixed size, trivially copyable.
#pragma once
#include <cstdint>
#include <type_traits>

#include "suspd/realtime/loop_state.hpp"

namespace suspd::daemon {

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
    std::uint32_t overruns = 0;        // consecutive overruns before this tick
    std::uint8_t saturated = 0;        // 1: the controller's command was clamped to the valve range
    std::uint32_t missed = 0;          // slots skipped just before this tick (a gap of missed+1 periods)
    // Format 3: appended, so a format-2 record is this record's first 168 bytes.
    double road_cmd = 0;               // m, the road servo's (limited) position command written this tick
};
static_assert(std::is_trivially_copyable_v<TickRecord>);

}  // namespace suspd::daemon
