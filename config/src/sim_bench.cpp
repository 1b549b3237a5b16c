#include "suspd/config/sim_bench.hpp"

namespace suspd::config {

drivers::SimDaqConfig sim_daq_config(const Scenario& sc, double control_rate_hz) {
    drivers::SimDaqConfig dc;
    dc.plant = sc.plant;
    dc.sensors = sc.sensors;
    dc.plant_rate_hz = sc.plant_rate_hz;
    dc.control_rate_hz = control_rate_hz;
    dc.faults = sc.faults;
    return dc;
}

drivers::ChannelMap sim_channel_map(const Scenario& sc) {
    drivers::ChannelMap m;
    m.device = "sim";
    m.board = "sim";
    m.chassis.kind = drivers::PositionChannel::Kind::Counter;
    m.chassis.counter = {0, 8, 10, -1, sc.sensors.encoder_m_per_count, 1};
    m.wheel.kind = drivers::PositionChannel::Kind::Counter;
    m.wheel.counter = {1, 3, 11, -1, sc.sensors.encoder_m_per_count, 1};
    m.road.kind = drivers::PositionChannel::Kind::Analog;
    m.road.analog = {0, 0, drivers::Aref::Diff, sc.sensors.road_m_per_volt, 0.0};
    m.accel = {1, 0, drivers::Aref::Diff, 1.0 / sc.sensors.accel_v_per_mps2, 0.0};
    m.valve.channel = 0;
    m.valve.v_min = sc.plant.u_min;
    m.valve.v_max = sc.plant.u_max;
    m.valve.bias_v = sc.plant.u0;
    m.valve.safe_v = sc.plant.u0;  // the passive state: the spring at its equilibrium pressure
    m.zero_samples = 1;  // unused: offline runs start at rest with known counts (Tick zero=false)
    return m;
}

}  // namespace suspd::config
