// check_channel_map: what the 6229 can serve, and the reasons given when it cannot.
#include <catch2/catch.hpp>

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
