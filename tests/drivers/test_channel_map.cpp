// check_channel_map: what the 6229 can serve, and the reasons given when it cannot.
#include <catch2/catch.hpp>

#include <limits>
#include <string>

#include "bench_map.hpp"
#include "suspd/drivers/channel_map.hpp"

using namespace suspd::drivers;
using Catch::Matchers::Contains;

TEST_CASE("the bench map is accepted", "[channel_map]") {
    CHECK(check_channel_map(suspd::test::bench_map()).empty());
    CHECK(check_channel_map(suspd::test::bench_map(), 2, 32, 4).empty());
}

TEST_CASE("a third counter is refused, naming the channel", "[channel_map]") {
    ChannelMap m = suspd::test::bench_map();
    m.road.kind = PositionChannel::Kind::Counter;
    m.road.counter = CounterInput{1, 4, 12, -1, 1.0e-5, 1};
    const std::string r = check_channel_map(m);
    CHECK_THAT(r, Contains("road position needs counter number 3"));
    CHECK_THAT(r, Contains("only 2 counters"));
    CHECK_THAT(r, Contains("analog"));
    // A board with one counter refuses the wheel's.
    CHECK_THAT(check_channel_map(suspd::test::bench_map(), 1, 32), Contains("wheel position needs counter number 2"));
}

TEST_CASE("duplicate counters and PFI pins are refused", "[channel_map]") {
    ChannelMap m = suspd::test::bench_map();
    m.wheel.counter.counter = 0;
    CHECK_THAT(check_channel_map(m), Contains("wheel position: counter 0 is already used by the chassis position"));

    m = suspd::test::bench_map();
    m.wheel.counter.pfi_b = 10;  // the chassis encoder's B phase
    CHECK_THAT(check_channel_map(m), Contains("PFI10 is already wired to the chassis encoder"));

    m = suspd::test::bench_map();
    m.chassis.counter.pfi_b = 8;  // same pin as A
    CHECK_THAT(check_channel_map(m), Contains("phases A and B need distinct PFI pins"));

    m = suspd::test::bench_map();
    m.chassis.counter.pfi_a = 16;
    CHECK_THAT(check_channel_map(m), Contains("PFI16 for phase A does not exist"));

    m = suspd::test::bench_map();
    m.chassis.counter.counter = 2;
    CHECK_THAT(check_channel_map(m), Contains("chassis position: counter 2 does not exist"));
}

TEST_CASE("counter scale and direction are checked", "[channel_map]") {
    ChannelMap m = suspd::test::bench_map();
    m.wheel.counter.direction = 0;
    CHECK_THAT(check_channel_map(m), Contains("direction must be +1 or -1"));
    m = suspd::test::bench_map();
    m.wheel.counter.m_per_count = 0.0;
    CHECK_THAT(check_channel_map(m), Contains("m_per_count"));
}

TEST_CASE("duplicate AI channels are refused, differential pairs included", "[channel_map]") {
    ChannelMap m = suspd::test::bench_map();
    m.road.analog.channel = 1;  // the accelerometer's
    CHECK_THAT(check_channel_map(m), Contains("accel: AI channel 1 is already used by the road signal"));

    m = suspd::test::bench_map();
    m.road.analog.channel = 9;  // AI 9 is the accelerometer's (AI 1, differential) negative input
    m.road.analog.aref = Aref::Ground;
    CHECK_THAT(check_channel_map(m), Contains("AI channel 9 (its differential pair) is already used by the road"));

    m = suspd::test::bench_map();
    m.accel.channel = 8;  // AI 8 is the road's (AI 0, differential) negative input
    m.accel.aref = Aref::Ground;
    CHECK_THAT(check_channel_map(m), Contains("accel: AI channel 8 is already used by the road signal"));

    m = suspd::test::bench_map();
    m.accel.channel = 9;  // AI 9 cannot be the positive input of a differential pair
    CHECK_THAT(check_channel_map(m), Contains("AI channel 9 cannot be differential"));
}

TEST_CASE("AI and AO channels beyond the card are refused", "[channel_map]") {
    ChannelMap m = suspd::test::bench_map();
    m.accel.channel = 32;
    m.accel.aref = Aref::Ground;
    CHECK_THAT(check_channel_map(m), Contains("accel: AI channel 32 does not exist (the card has AI 0..31)"));

    m = suspd::test::bench_map();
    m.valve.channel = 4;
    CHECK_THAT(check_channel_map(m), Contains("valve: AO channel 4 does not exist (the card has AO 0..3)"));
    CHECK(check_channel_map(m, 2, 32, 8).empty());

    m = suspd::test::bench_map();
    m.accel.gain = 0.0;
    CHECK_THAT(check_channel_map(m), Contains("gain"));
}

TEST_CASE("valve voltages outside the valve range are refused", "[channel_map]") {
    ChannelMap m = suspd::test::bench_map();
    m.valve.safe_v = 12.0;
    CHECK_THAT(check_channel_map(m), Contains("safe voltage 12 V is outside the valve range [0, 10] V"));
    m = suspd::test::bench_map();
    m.valve.bias_v = -1.0;
    CHECK_THAT(check_channel_map(m), Contains("bias voltage -1 V is outside"));
    m = suspd::test::bench_map();
    m.valve.v_min = 10.0;
    CHECK_THAT(check_channel_map(m), Contains("is empty"));
    m = suspd::test::bench_map();
    m.valve.slew_v_per_s = -1.0;
    CHECK_THAT(check_channel_map(m), Contains("slew"));
    m = suspd::test::bench_map();
    m.zero_samples = 0;
    CHECK_THAT(check_channel_map(m), Contains("zero_samples"));
}

TEST_CASE("the bench map is config/bench.yaml's wiring", "[channel_map]") {
    const ChannelMap m = suspd::test::bench_map();
    CHECK(m.road.kind == PositionChannel::Kind::Analog);
    CHECK(m.road.analog.channel == 0);
    CHECK(m.road.analog.gain == 0.01);
    CHECK(m.accel.channel == 1);
    CHECK(m.accel.gain == Approx(9.8097).epsilon(1e-5));  // 1 / 0.10194 V/(m/s^2)
    CHECK(m.chassis.counter.counter == 0);
    CHECK(m.chassis.counter.pfi_a == 8);
    CHECK(m.chassis.counter.pfi_b == 10);
    CHECK(m.wheel.counter.counter == 1);
    CHECK(m.wheel.counter.pfi_a == 3);
    CHECK(m.wheel.counter.pfi_b == 11);
    CHECK(m.chassis.counter.pfi_z == -1);
    CHECK(m.wheel.counter.pfi_z == -1);
    CHECK(m.valve.safe_v == 5.0);
    CHECK(m.valve.bias_v == 5.0);
    CHECK(m.zero_samples == 500);
}

TEST_CASE("aref other is refused: on M-series it selects the internal calibration source", "[channel_map]") {
    ChannelMap m = suspd::test::bench_map();
    m.accel.aref = Aref::Other;
    const std::string r = check_channel_map(m);
    CHECK_THAT(r, Contains("accel: aref 'other'"));
    CHECK_THAT(r, Contains("internal calibration source"));
    CHECK_THAT(r, Contains("not the AI pin"));
    m = suspd::test::bench_map();
    m.road.analog.aref = Aref::Other;
    CHECK_THAT(check_channel_map(m), Contains("road position: aref 'other'"));
    m.road.analog.aref = Aref::Ground;
    CHECK(check_channel_map(m).empty());
}

TEST_CASE("an index (Z) input on a position encoder is refused: it reloads the count every drum turn", "[channel_map]") {
    for (int pin : {0, 4, 9, 15}) {
        ChannelMap m = suspd::test::bench_map();
        m.chassis.counter.pfi_z = pin;
        const std::string r = check_channel_map(m);
        INFO("pfi_z " << pin << ": " << r);
        CHECK_THAT(r, Contains("chassis position: pfi_z " + std::to_string(pin)));
        CHECK_THAT(r, Contains("reloads the count"));
        CHECK_THAT(r, Contains("once per turn"));
        CHECK_THAT(r, Contains("set pfi_z to -1"));
    }
    ChannelMap m = suspd::test::bench_map();
    m.wheel.counter.pfi_z = 4;
    CHECK_THAT(check_channel_map(m), Contains("wheel position: pfi_z 4"));
    m.wheel.counter.pfi_z = -2;
    CHECK_THAT(check_channel_map(m), Contains("wheel position: pfi_z -2 is not -1"));
}

namespace {
ChannelMap with_servo() {
    ChannelMap m = suspd::test::bench_map();
    m.road_servo.enabled = true;  // the defaults: AO 1, 100 V/m, 0 V at rest, 0.04 m stroke
    return m;
}
}  // namespace

TEST_CASE("the road servo is checked only when wired, and the defaults are accepted", "[channel_map][servo]") {
    ChannelMap m = suspd::test::bench_map();
    REQUIRE_FALSE(m.road_servo.enabled);
    m.road_servo.channel = 0;  // would clash with the valve, but no servo is wired
    m.road_servo.volts_per_m = std::numeric_limits<double>::quiet_NaN();
    CHECK(check_channel_map(m).empty());
    CHECK(check_channel_map(with_servo()).empty());
}

TEST_CASE("the road servo's AO channel must exist and be its own", "[channel_map][servo]") {
    ChannelMap m = with_servo();
    m.road_servo.channel = 4;
    CHECK_THAT(check_channel_map(m), Contains("road_servo: AO channel 4 does not exist (the card has AO 0..3)"));
    CHECK(check_channel_map(m, 2, 32, 8).empty());
    m.road_servo.channel = -1;
    CHECK_THAT(check_channel_map(m), Contains("road_servo: AO channel -1 does not exist"));
    m = with_servo();
    m.road_servo.channel = 1;
    CHECK_THAT(check_channel_map(m, 2, 32, 1), Contains("the card has AO 0..0"));
    m.road_servo.channel = 0;
    CHECK_THAT(check_channel_map(m),
               Contains("road_servo: AO channel 0 is the valve's: the servo needs an AO channel of its own"));
    m = with_servo();
    m.road_servo.range = -1;
    CHECK_THAT(check_channel_map(m), Contains("road_servo: AO range -1 is not a range index"));
}

TEST_CASE("the road servo's scale must keep the whole stroke inside the AO's +-10 V", "[channel_map][servo]") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    ChannelMap m = with_servo();
    m.road_servo.volts_per_m = 0.0;
    CHECK_THAT(check_channel_map(m), Contains("road_servo: volts_per_m must be a finite, non-zero number"));
    m.road_servo.volts_per_m = inf;
    CHECK_THAT(check_channel_map(m), Contains("volts_per_m"));
    m = with_servo();
    m.road_servo.volts_per_m = -100.0;  // a drive wired the other way round is fine
    CHECK(check_channel_map(m).empty());
    m = with_servo();
    m.road_servo.offset_v = nan;
    CHECK_THAT(check_channel_map(m), Contains("road_servo: offset_v must be a finite voltage"));
    m = with_servo();
    for (double bad : {0.0, -0.01, nan}) {
        m.road_servo.stroke_m = bad;
        CHECK_THAT(check_channel_map(m), Contains("road_servo: stroke_m must be a positive number of metres"));
    }
    // 2 V + 200 V/m * 0.04 m = 10 V: at the limit; 2.5 V + 8 V = 10.5 V is beyond it, and so
    // is -2.5 V (the limit is on |offset| + |scale| stroke: both ends of the stroke).
    m = with_servo();
    m.road_servo.volts_per_m = 200.0;
    m.road_servo.offset_v = 2.0;
    CHECK(check_channel_map(m).empty());
    m.road_servo.offset_v = 2.5;
    CHECK_THAT(check_channel_map(m), Contains("|offset_v| + |volts_per_m| * stroke_m = 10.5 V, beyond the AO's +-10 V"));
    CHECK_THAT(check_channel_map(m), Contains("lower volts_per_m or stroke_m"));
    m.road_servo.offset_v = -2.5;
    CHECK_THAT(check_channel_map(m), Contains("10.5 V"));
    m = with_servo();
    m.road_servo.stroke_m = 0.2;  // 100 V/m * 0.2 m = 20 V
    CHECK_THAT(check_channel_map(m), Contains("= 20 V, beyond"));
}

TEST_CASE("the road servo's limits must be positive (the following-error time and the ramp may be 0)",
          "[channel_map][servo]") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    struct Case {
        double RoadServoChannel::*member;
        double bad;
        const char* message;
    };
    const Case cases[] = {
        {&RoadServoChannel::max_velocity, 0.0, "road_servo: max_velocity must be a positive number of m/s (got 0)"},
        {&RoadServoChannel::max_velocity, nan, "max_velocity"},
        {&RoadServoChannel::max_acceleration, -2.0, "road_servo: max_acceleration must be a positive number of m/s^2 (got -2)"},
        {&RoadServoChannel::ramp_s, -1.0, "road_servo: ramp_s must be a number of seconds >= 0 (got -1)"},
        {&RoadServoChannel::ramp_s, nan, "ramp_s"},
        {&RoadServoChannel::max_following_error, 0.0, "road_servo: max_following_error must be a positive number of metres"},
        {&RoadServoChannel::following_error_s, -0.1, "road_servo: following_error_s must be a number of seconds >= 0"},
    };
    for (const Case& c : cases) {
        ChannelMap m = with_servo();
        m.road_servo.*c.member = c.bad;
        CHECK_THAT(check_channel_map(m), Contains(c.message));
    }
    ChannelMap m = with_servo();
    m.road_servo.ramp_s = 0.0;
    m.road_servo.following_error_s = 0.0;
    CHECK(check_channel_map(m).empty());
}
