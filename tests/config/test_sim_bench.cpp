// A scenario as the simulated bench (config/sim_bench.hpp): the SimDaq and its channel map.
#include <catch2/catch.hpp>

#include <string>

#include "suspd/config/sim_bench.hpp"

using namespace suspd;

TEST_CASE("config/sim_bench: the SimDaq takes the scenario's plant, sensors, rates and faults") {
    config::ScenarioOptions o;
    o.sets = {{"sensors.level", "bench"}, {"plant.cs", "150"}, {"sim.plant_rate", "20000"},
              {"faults", "[{kind: nan_code, signal: accel, start: 1.5, duration: 0.1}]"}};
    const config::Scenario sc = config::load_scenario("paper-bump", o);
    const drivers::SimDaqConfig dc = config::sim_daq_config(sc, 500.0);
    CHECK(dc.plant.cs == 150.0);
    CHECK(dc.plant.ms0 == sc.plant.ms0);
    CHECK(dc.plant.mass_amp == sc.plant.mass_amp);
    CHECK(dc.sensors.seed == sc.sensors.seed);
    CHECK(dc.sensors.encoder_m_per_count == sc.sensors.encoder_m_per_count);
    CHECK(dc.sensors.accel_noise_rms == sc.sensors.accel_noise_rms);
    CHECK(dc.plant_rate_hz == 20000.0);
    CHECK(dc.control_rate_hz == 500.0);  // the caller's rate (the daemon loop's), not the scenario's
    REQUIRE(dc.faults.size() == 1);
    CHECK(dc.faults[0].kind == drivers::Fault::Kind::NanCode);
    CHECK(dc.faults[0].start == 1.5);
    CHECK(dc.initial_count[0] == 0);
    CHECK(dc.initial_count[1] == 0);
}

TEST_CASE("config/sim_bench: the simulated card is wired like the bench, scaled by the sensors") {
    config::ScenarioOptions o;
    o.sets = {{"sensors.level", "stress"}, {"plant.u0", "4"}, {"plant.u_max", "9"}};
    const config::Scenario sc = config::load_scenario("paper-bump", o);
    const drivers::ChannelMap m = config::sim_channel_map(sc);
    CHECK(m.device == "sim");
    CHECK(m.board == "sim");
    CHECK(m.chassis.kind == drivers::PositionChannel::Kind::Counter);
    CHECK(m.chassis.counter.counter == 0);
    CHECK(m.chassis.counter.pfi_a == 8);
    CHECK(m.chassis.counter.pfi_b == 10);
    CHECK(m.chassis.counter.pfi_z == -1);
    CHECK(m.chassis.counter.m_per_count == sc.sensors.encoder_m_per_count);
    CHECK(m.chassis.counter.direction == 1);
    CHECK(m.wheel.counter.counter == 1);
    CHECK(m.wheel.counter.pfi_a == 3);
    CHECK(m.wheel.counter.pfi_b == 11);
    CHECK(m.wheel.counter.m_per_count == sc.sensors.encoder_m_per_count);
    CHECK(m.road.kind == drivers::PositionChannel::Kind::Analog);
    CHECK(m.road.analog.channel == 0);
    CHECK(m.road.analog.aref == drivers::Aref::Diff);
    CHECK(m.road.analog.gain == sc.sensors.road_m_per_volt);
    CHECK(m.accel.channel == 1);
    CHECK(m.accel.gain == 1.0 / sc.sensors.accel_v_per_mps2);  // bit for bit: the same expression
    CHECK(m.accel.offset == 0.0);
    CHECK(m.valve.channel == 0);
    CHECK(m.valve.v_min == sc.plant.u_min);
    CHECK(m.valve.v_max == 9.0);
    CHECK(m.valve.bias_v == 4.0);
    CHECK(m.valve.safe_v == 4.0);  // the passive state
    CHECK(m.zero_samples == 1);
    CHECK(drivers::check_channel_map(m).empty());
}

TEST_CASE("config/sim_bench: fault kinds are the drivers' names, each read as itself") {
    const char* names[] = {"stuck", "nan_code", "out_of_range", "read_error", "counter_jump",
                           "counter_wrap", "noise_burst", "valve_stuck", "late_tick"};
    for (const char* n : names) {
        INFO(n);
        config::ScenarioOptions o;
        o.sets = {{"faults", std::string("[{kind: ") + n + "}]"}};
        const config::Scenario sc = config::load_scenario("paper-bump", o);
        REQUIRE(sc.faults.size() == 1);
        CHECK(std::string(drivers::to_string(sc.faults[0].kind)) == n);
    }
    // `nan` used to be accepted and read as `stuck`.
    config::ScenarioOptions o;
    o.sets = {{"faults", "[{kind: nan}]"}};
    try {
        (void)config::load_scenario("paper-bump", o);
        FAIL("kind: nan was accepted");
    } catch (const config::ConfigError& e) {
        CHECK_THAT(e.what(), Catch::Contains("faults[0].kind: 'nan' is not allowed; allowed: stuck, nan_code, "));
    }
}
