// The channel map the drivers tests use: the bench's wiring as config/bench.yaml describes it.
#pragma once
#include "suspd/drivers/channel_map.hpp"

namespace suspd::test {

// chassis: counter 0 (A PFI8, B PFI10, Z PFI9); wheel: counter 1 (A PFI3, B PFI11, no index);
// road: analog AI 1 (0.01 m/V, differential); accel: AI 0 (1 V/g, differential); valve AO 0.
inline drivers::ChannelMap bench_map() {
    using namespace suspd::drivers;
    ChannelMap m;
    m.chassis.kind = PositionChannel::Kind::Counter;
    m.chassis.counter = CounterInput{0, 8, 10, 9, 1.0e-5, 1};
    m.wheel.kind = PositionChannel::Kind::Counter;
    m.wheel.counter = CounterInput{1, 3, 11, -1, 1.0e-5, 1};
    m.road.kind = PositionChannel::Kind::Analog;
    m.road.analog = AnalogInput{1, 0, Aref::Diff, 0.01, 0.0};
    m.accel = AnalogInput{0, 0, Aref::Diff, 9.81, 0.0};
    m.valve = ValveChannel{0, 0, 0.0, 10.0, 0.0, 5.0, 0.0};
    m.zero_samples = 4;
    return m;
}

}  // namespace suspd::test
