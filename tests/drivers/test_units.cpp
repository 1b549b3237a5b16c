// Units: wrap-safe counter differencing, direction, calibrated volts, zeroing, corrupt codes.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>

#include "bench_map.hpp"
#include "no_alloc.hpp"
#include "suspd/drivers/ai_layout.hpp"
#include "suspd/drivers/units.hpp"

using namespace suspd::drivers;

namespace {

// The bench map's accelerometer gain, m/s^2 per V (1 / 0.10194 V/(m/s^2)).
const double kAccGain = 1.0 / suspd::test::kBenchAccelSensitivity;

// Slots of the bench map (slot 0 = road, slot 1 = accel) with 1 mV per code, 0 V at code 0.
AiSlots millivolt_slots(const ChannelMap& m) {
    AiSlots s = make_ai_slots(m);
    for (int i = 0; i < s.count; ++i) s.to_volts[static_cast<std::size_t>(i)] = Poly{{0.0, 1.0e-3, 0.0, 0.0}, 0.0, 1};
    return s;
}

RawInputs raw(std::uint32_t c0, std::uint32_t c1, std::uint32_t road = 0, std::uint32_t acc = 0) {
    RawInputs r;
    r.counter = {c0, c1};
    r.ai = {road, acc, 0, 0};
    return r;
}

}  // namespace

TEST_CASE("ai slots follow chassis, wheel, road, accel order", "[units]") {
    const ChannelMap m = suspd::test::bench_map();
    const AiSlots s = make_ai_slots(m);
    REQUIRE(s.count == 2);  // road (analog) and accel; chassis and wheel are counters
    CHECK(s.signal[0] == Signal::Road);
    CHECK(s.signal[1] == Signal::Accel);
    CHECK(slot_of(s, Signal::Accel) == 1);
    CHECK(slot_of(s, Signal::Chassis) == -1);
}

TEST_CASE("counter wrap across 2^32 gives continuous metres", "[units]") {
    const ChannelMap m = suspd::test::bench_map();
    Units u(m, millivolt_slots(m));
    // Start 16 counts below 2^32 and move +8 counts a tick: after k ticks the position is
    // 8 k counts * 1e-5 m = 8e-5 k m, although the register wraps to 0x00000000 at k = 2.
    std::uint32_t reg = 0xFFFFFFF0u;
    u.convert(raw(reg, 0));
    for (int k = 1; k <= 4; ++k) {
        reg += 8u;
        const Engineering e = u.convert(raw(reg, 0));
        CHECK(e.x_chassis == Approx(8.0e-5 * k).margin(1e-15));
    }
    CHECK(reg == 0x00000010u);  // the register did wrap
    // And back down across the wrap: 5 ticks of -8 counts -> 32 - 40 = -8 counts = -8e-5 m.
    for (int k = 0; k < 5; ++k) reg -= 8u;
    const Engineering e = u.convert(raw(reg, 0));
    CHECK(reg == 0xFFFFFFE8u);  // 16 - 40 = -24 = 2^32 - 24
    CHECK(e.x_chassis == Approx(-8.0e-5).margin(1e-15));
}

TEST_CASE("counter wrap across 2^31 (signed overflow) gives continuous metres", "[units]") {
    const ChannelMap m = suspd::test::bench_map();
    Units u(m, millivolt_slots(m));
    // 0x7FFFFFF0 = INT32_MAX - 15; +32 counts reaches 0x80000010, which read as int32 is
    // -2147483632: a naive signed difference would jump by -2^32; the modular one gives +32.
    std::uint32_t reg = 0x7FFFFFF0u;
    u.convert(raw(reg, 0));
    reg += 32u;
    const Engineering e = u.convert(raw(reg, 0));
    CHECK(static_cast<std::int32_t>(reg) < 0);
    CHECK(e.x_chassis == Approx(32 * 1.0e-5).margin(1e-15));
}

TEST_CASE("direction -1 reverses the sign of a counter position", "[units]") {
    ChannelMap m = suspd::test::bench_map();
    m.wheel.counter.direction = -1;
    Units u(m, millivolt_slots(m));
    u.convert(raw(0, 1000));
    // +100 counts on counter 1 with direction -1: x = -1 * 100 * 1e-5 = -1e-3 m.
    const Engineering e = u.convert(raw(0, 1100));
    CHECK(e.x_wheel == Approx(-1.0e-3).margin(1e-15));
    CHECK(e.x_chassis == Approx(0.0).margin(1e-15));
}

TEST_CASE("analog signals: gain * volts + offset through the slot polynomial", "[units]") {
    ChannelMap m = suspd::test::bench_map();
    m.road.analog.offset = 0.002;
    AiSlots s = make_ai_slots(m);
    // A cubic to_volts for the accel slot: v = 0.01 + 3.05e-4 d + 1e-10 d^2 + 2e-15 d^3, d = raw - 32768.
    s.to_volts[1] = Poly{{0.01, 3.05e-4, 1.0e-10, 2.0e-15}, 32768.0, 3};
    s.to_volts[0] = Poly{{0.0, 1.0e-3, 0.0, 0.0}, 0.0, 1};
    Units u(m, s);
    // road: 1500 codes * 1 mV = 1.5 V -> 0.01 m/V * 1.5 V + 0.002 m = 0.017 m.
    // accel: d = 10000 -> 0.01 + 3.05 + 0.01 + 0.002 = 3.072 V -> 3.072 / 0.10194 = 30.1354 m/s^2.
    const Engineering e = u.convert(raw(0, 0, 1500, 42768));
    CHECK(e.volts[0] == Approx(1.5));
    CHECK(e.x_road == Approx(0.017));
    CHECK(e.volts[1] == Approx(3.072));
    CHECK(e.acc == Approx(3.072 * kAccGain));
    CHECK(e.acc == Approx(30.1354).epsilon(1e-5));
}

TEST_CASE("a code above maxdata converts to NaN", "[units]") {
    const ChannelMap m = suspd::test::bench_map();
    AiSlots s = millivolt_slots(m);
    s.maxdata = 65535;
    Units u(m, s);
    const Engineering ok = u.convert(raw(0, 0, 65535, 1000));
    CHECK(ok.x_road == Approx(0.01 * 65.535));  // the rail code is still a number
    const Engineering bad = u.convert(raw(0, 0, 1000, 65536));
    CHECK(std::isnan(bad.volts[1]));
    CHECK(std::isnan(bad.acc));
    CHECK(bad.x_road == Approx(0.01));  // the other slot is unaffected
}

TEST_CASE("zeroing at rest averages N samples into offsets", "[units]") {
    ChannelMap m = suspd::test::bench_map();
    m.zero_samples = 4;
    Units u(m, millivolt_slots(m));
    u.begin_zeroing();
    // Four ticks: chassis counts 0, 10, 20, 30 (mean 15 counts = 1.5e-4 m); road codes
    // 1000, 1002, 998, 1000 (mean 1 V = 0.01 m); accel codes 2000 each (2 V / 0.10194 = 19.62 m/s^2).
    const std::uint32_t chassis[4] = {0, 10, 20, 30};
    const std::uint32_t road[4] = {1000, 1002, 998, 1000};
    for (int i = 0; i < 4; ++i) {
        CHECK_FALSE(u.zeroing_done());
        u.add_zero_sample(u.convert(raw(chassis[i], 0, road[i], 2000)));
    }
    // A corrupt tick is skipped, not averaged in.
    u.add_zero_sample(u.convert(raw(30, 0, 1000, 70000)));
    CHECK(u.zero_count() == 4);
    REQUIRE(u.zeroing_done());
    u.commit_zero();
    CHECK(u.zero().x_chassis == Approx(1.5e-4));
    CHECK(u.zero().x_road == Approx(0.01));
    CHECK(u.zero().acc == Approx(2.0 * kAccGain));
    // At the mean rest values every signal now reads 0.
    const Engineering e = u.convert(raw(15, 0, 1000, 2000));
    CHECK(e.x_chassis == Approx(0.0).margin(1e-15));
    CHECK(e.x_road == Approx(0.0).margin(1e-15));
    CHECK(e.acc == Approx(0.0).margin(1e-12));
    // Zeroing again at the same rest gives the same offsets (sums are taken before offsets).
    u.begin_zeroing();
    for (int i = 0; i < 4; ++i) u.add_zero_sample(u.convert(raw(15, 0, 1000, 2000)));
    u.commit_zero();
    CHECK(u.zero().x_chassis == Approx(1.5e-4));
    CHECK(u.zero().acc == Approx(2.0 * kAccGain));
}

TEST_CASE("convert and zeroing do not allocate", "[units][rt]") {
    const ChannelMap m = suspd::test::bench_map();
    Units u(m, millivolt_slots(m));
    suspd::test::NoAllocScope guard;
    u.begin_zeroing();
    double sum = 0.0;
    for (std::uint32_t k = 0; k < 10000; ++k) {
        const Engineering e = u.convert(raw(k * 977u, 0xFFFFFFFFu - k, k & 0xFFFFu, 30000));
        u.add_zero_sample(e);
        sum += e.x_chassis;
    }
    u.commit_zero();
    REQUIRE(guard.allocations() == 0);
    CHECK(std::isfinite(sum));
}
