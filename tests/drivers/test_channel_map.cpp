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
    m.chassis.counter.pfi_z = 8;  // same pin as A
    CHECK_THAT(check_channel_map(m), Contains("distinct PFI pins"));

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
    m.road.analog.channel = 0;  // the accelerometer's
    CHECK_THAT(check_channel_map(m), Contains("accel: AI channel 0 is already used by the road signal"));

    m = suspd::test::bench_map();
    m.road.analog.channel = 8;  // AI 8 is the accelerometer's (AI 0, differential) negative input
    m.road.analog.aref = Aref::Ground;
    CHECK_THAT(check_channel_map(m), Contains("AI channel 8 (its differential pair) is already used by the road"));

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
