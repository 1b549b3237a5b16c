// Sensor models of the simulated bench (MODEL.md §5).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "suspd/sim/sensors.hpp"

using namespace suspd::sim;

TEST_CASE("sensors: Rng is deterministic per seed with uniform and gaussian draws", "[sim][sensors]") {
    Rng a(42), b(42), c(43);
    int same = 0;
    for (int i = 0; i < 1000; ++i) {
        const std::uint64_t x = a.next();
        REQUIRE(x == b.next());
        same += x == c.next();
    }
    CHECK(same == 0);
    // Seed 0 works too (splitmix64 spreads it; xoshiro's state must not be all zero).
    Rng z(0);
    CHECK(z.next() != 0U);

    Rng u(7);
    double lo = 1.0, hi = 0.0, sum = 0.0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        const double v = u.uniform();
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        sum += v;
    }
    CHECK(lo >= 0.0);
    CHECK(hi < 1.0);
    // Mean 1/2, standard error sqrt(1/12/n) = 6.5e-4: 5 sigma.
    CHECK(sum / n == Approx(0.5).margin(3.2e-3));

    Rng g(9);
    double s1 = 0.0, s2 = 0.0;
    for (int i = 0; i < n; ++i) {
        const double v = g.gaussian();
        s1 += v;
        s2 += v * v;
    }
    // Mean 0 (standard error 1/sqrt(n) = 2.2e-3), variance 1 (standard error sqrt(2/n) = 3.2e-3): 5 sigma.
    CHECK(s1 / n == Approx(0.0).margin(0.011));
    CHECK(s2 / n == Approx(1.0).margin(0.016));
}

TEST_CASE("sensors: named levels", "[sim][sensors]") {
    const SensorParams ideal = sensor_level(SensorLevel::Ideal);
    CHECK(ideal.encoder_m_per_count == 1e-7);
    CHECK(ideal.accel_noise_rms == 0.0);
    CHECK(ideal.accel_bias == 0.0);
    CHECK(ideal.ac_corner_hz == 0.0);
    CHECK(ideal.accel_range >= 1e6);
    const SensorParams bench = sensor_level(SensorLevel::Bench);
    CHECK(bench.encoder_m_per_count == 1e-5);
    CHECK(bench.accel_noise_rms == 0.01);
    CHECK(bench.ac_corner_hz == 0.5);
    CHECK(bench.accel_v_per_mps2 == Approx(1.0 / 9.81));  // 1 V/g
    CHECK(bench.adc_bits == 16);
    CHECK(bench.adc_vmin == -10.0);
    CHECK(bench.adc_vmax == 10.0);
    const SensorParams stress = sensor_level(SensorLevel::Stress);
    CHECK(stress.encoder_m_per_count == 1e-4);
    CHECK(stress.accel_noise_rms == 0.05);
    CHECK(stress.ac_corner_hz == 0.5);

    SensorLevel lv = SensorLevel::Ideal;
    CHECK(parse_sensor_level("bench", lv));
    CHECK(lv == SensorLevel::Bench);
    CHECK(parse_sensor_level("stress", lv));
    CHECK(lv == SensorLevel::Stress);
    CHECK(parse_sensor_level("ideal", lv));
    CHECK(lv == SensorLevel::Ideal);
    CHECK_FALSE(parse_sensor_level("Bench ", lv));
    CHECK_FALSE(parse_sensor_level(nullptr, lv));
    CHECK(lv == SensorLevel::Ideal);
}

TEST_CASE("sensors: encoder counts and direction and 32-bit wrap", "[sim][sensors]") {
    // 0.25 m/count is exact in binary, so the floors below are exact.
    const Encoder up(0.25, +1, 0U);
    CHECK(up.counts(0.0) == 0U);
    CHECK(up.counts(0.26) == 1U);
    CHECK(up.counts(0.76) == 3U);
    CHECK(up.counts(-0.1) == 0xFFFFFFFFU);  // floor(-0.4) = -1, modulo 2^32
    const Encoder down(0.25, -1, 100U);
    CHECK(down.counts(0.76) == 97U);       // 100 - 3
    // 2^31 + 7 counts from an initial 2^31: 2^32 + 7 = 7 modulo 2^32.
    const Encoder half(0.25, +1, 0x80000000U);
    CHECK(half.counts(0.25 * (2147483648.0 + 7.0) + 0.1) == 7U);
    // A position that needs more than 2^31 counts: 2^31 + 1 reads as 2147483649 (int32: negative).
    CHECK(up.counts(0.25 * (2147483648.0 + 1.0) + 0.1) == 2147483649U);
    CHECK(static_cast<std::int32_t>(up.counts(0.25 * (2147483648.0 + 1.0) + 0.1)) == -2147483647);
    // 2^32 + 5 counts wrap to 5.
    CHECK(up.counts(0.25 * (4294967296.0 + 5.0) + 0.1) == 5U);
    // The bench resolution: 1e-5 m/count, 12.3 mm = 1230 counts (floor(1230.0000000000002)).
    const Encoder bench(1e-5, +1, 0U);
    CHECK(bench.counts(0.012305) == 1230U);
    CHECK(up.counts(std::numeric_limits<double>::quiet_NaN()) == 0U);
}

TEST_CASE("sensors: converter codes at the ends and mid-scale", "[sim][sensors]") {
    const Converter adc(16, -10.0, 10.0);
    CHECK(adc.maxdata() == 65535U);
    CHECK(adc.code(-10.0) == 0U);
    CHECK(adc.code(10.0) == 65535U);
    CHECK(adc.code(-20.0) == 0U);
    CHECK(adc.code(20.0) == 65535U);
    // 0 V: (0 + 10)/20 * 65535 = 32767.5, a tie: rounded up to 32768.
    CHECK(adc.code(0.0) == 32768U);
    // One LSB = 20/65535 = 305.18 uV: 1.0 V -> 3276.75 + 32767.5 = 36044.25 -> 36044.
    CHECK(adc.code(1.0) == 36044U);
    CHECK(adc.volts(0U) == -10.0);
    CHECK(adc.volts(65535U) == 10.0);
    CHECK(adc.volts(32768U) == Approx(10.0 / 65535.0).epsilon(1e-9));  // -10 + 32768 * 20/65535
    CHECK(adc.code(std::numeric_limits<double>::quiet_NaN()) == 0U);
    const Converter c32(32, -10.0, 10.0);
    CHECK(c32.maxdata() == 0xFFFFFFFFU);
    CHECK(c32.code(10.0) == 0xFFFFFFFFU);
}

TEST_CASE("sensors: accelerometer AC coupling removes a constant acceleration", "[sim][sensors]") {
    SensorParams p = sensor_level(SensorLevel::Bench);
    p.accel_noise_rms = 0.0;
    const double fs = 1000.0;
    Accelerometer acc(p, fs);
    // A constant 2 m/s^2 from the first sample, starting from rest: a step into s/(s + wc).
    // Matched z: y[n] = 2 exp(-2 pi fc n/fs), in volts at 1 V/g.
    for (int n = 0; n < 3000; ++n) {
        const double v = acc.volts(2.0);
        const double expected = 2.0 * std::exp(-2.0 * std::numbers::pi * 0.5 * n / fs) / 9.81;
        REQUIRE(v == Approx(expected).margin(1e-14));
    }
    // After 3 s (1.5 time constants x 2 pi): 2 exp(-3 pi) = 1.6e-4 m/s^2 left.
    CHECK(acc.volts(2.0) * 9.81 == Approx(2.0 * std::exp(-2.0 * std::numbers::pi * 0.5 * 3.0)).epsilon(1e-9));
    // A bias sits before the coupling: it decays the same way.
    SensorParams pb = p;
    pb.accel_bias = 0.3;
    Accelerometer biased(pb, fs);
    double last = 0.0;
    for (int n = 0; n < 5000; ++n) last = biased.volts(0.0);
    CHECK(last * 9.81 == Approx(0.3 * std::exp(-2.0 * std::numbers::pi * 0.5 * 4999 / fs)).epsilon(1e-9));
    // A 10 Hz sine passes (|H| = f/sqrt(f^2 + fc^2) = 0.99875).
    Accelerometer ac(p, fs);
    double peak = 0.0;
    for (int n = 0; n < 10000; ++n) {
        const double v = ac.volts(std::sin(2.0 * std::numbers::pi * 10.0 * n / fs)) * 9.81;
        if (n > 8000) peak = std::max(peak, std::fabs(v));
    }
    CHECK(peak == Approx(10.0 / std::sqrt(100.0 + 0.25)).epsilon(2e-3));
}

TEST_CASE("sensors: accelerometer DC coupling and clipping and noise per seed", "[sim][sensors]") {
    SensorParams ideal = sensor_level(SensorLevel::Ideal);
    Accelerometer dc(ideal, 1000.0);
    CHECK(dc.volts(2.0) == Approx(2.0 / 9.81).epsilon(1e-15));
    CHECK(dc.volts(2.0) == Approx(2.0 / 9.81).epsilon(1e-15));

    SensorParams clip = ideal;
    clip.accel_range = 49.05;
    Accelerometer cl(clip, 1000.0);
    CHECK(cl.volts(100.0) == Approx(5.0).epsilon(1e-14));   // 5 g at 1 V/g
    CHECK(cl.volts(-100.0) == Approx(-5.0).epsilon(1e-14));
    CHECK(cl.volts(std::numeric_limits<double>::quiet_NaN()) == Approx(-5.0).epsilon(1e-14));  // held

    const SensorParams bench = sensor_level(SensorLevel::Bench);
    Accelerometer n1(bench, 1000.0), n2(bench, 1000.0);
    SensorParams other = bench;
    other.seed = 2;
    Accelerometer n3(other, 1000.0);
    double first[100];
    int differ = 0;
    double s2 = 0.0;
    for (int i = 0; i < 100; ++i) {
        first[i] = n1.volts(0.0);
        REQUIRE(first[i] == n2.volts(0.0));
        differ += first[i] != n3.volts(0.0);
        s2 += first[i] * first[i];
    }
    CHECK(differ == 100);
    // reset() replays the same sequence.
    n1.reset();
    for (double f : first) REQUIRE(n1.volts(0.0) == f);
    // 0.01 m/s^2 RMS white noise after the coupling: about 0.01/9.81 V RMS (100 samples: +-30 %).
    CHECK(std::sqrt(s2 / 100.0) * 9.81 == Approx(0.01).epsilon(0.3));
}
