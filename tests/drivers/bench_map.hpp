// The channel map the drivers tests use: config/bench.yaml's `daq:` and `channels:`, key by key.
#pragma once
#include "suspd/drivers/channel_map.hpp"

namespace suspd::test {

// The accelerometer's sensitivity in bench.yaml, V/(m/s^2) (1 V/g); the map's gain is its inverse.
inline constexpr double kBenchAccelSensitivity = 0.10194;

// chassis: counter 0 (A PFI8, B PFI10, no index); wheel: counter 1 (A PFI3, B PFI11, no index),
// both 1e-5 m/count, direction +1; road: analog AI 0 (range 0, differential, 0.01 m/V);
// accel: AI 1 (range 0, differential, 0.10194 V/(m/s^2)); valve: AO 0, range 0, 0-10 V,
// bias 5 V, safe 5 V, no slew limit; 500 zeroing samples.
inline drivers::ChannelMap bench_map() {
    using namespace suspd::drivers;
    ChannelMap m;
    m.device = "/dev/comedi0";
    m.board = "pci-6229";
    m.calibration_file = "";
    m.chassis.kind = PositionChannel::Kind::Counter;
    m.chassis.counter = CounterInput{0, 8, 10, -1, 1.0e-5, 1};
    m.wheel.kind = PositionChannel::Kind::Counter;
    m.wheel.counter = CounterInput{1, 3, 11, -1, 1.0e-5, 1};
    m.road.kind = PositionChannel::Kind::Analog;
    m.road.analog = AnalogInput{0, 0, Aref::Diff, 0.01, 0.0};
    m.accel = AnalogInput{1, 0, Aref::Diff, 1.0 / kBenchAccelSensitivity, 0.0};
    m.valve = ValveChannel{0, 0, 0.0, 10.0, 5.0, 5.0, 0.0};
    m.zero_samples = 500;
    return m;
}

}  // namespace suspd::test
