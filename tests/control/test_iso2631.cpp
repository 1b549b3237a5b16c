// ISO 2631 weighting, Eq. (46), bilinear-transformed (control/src/iso2631.cpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <numbers>

#include "no_alloc.hpp"
#include "suspd/control/iso2631.hpp"

using suspd::control::Iso2631Filter;

namespace {
// Steady-state amplitude of the filter's response to sin(2 pi f t) sampled at fs: let the
// transient die (slowest pole -1.58 rad/s: e^(-1.58 * 25) ~ 7e-18), then correlate over
// whole periods: for y = A sin(wt + p), (2/N) |sum y e^(-j w t)| = A exactly.
double measured_gain(double f, double fs) {
    Iso2631Filter w(fs);
    const double dt = 1.0 / fs;
    const long settle = std::lround(25.0 * fs);
    const long n = std::lround(2.0 * fs);  // 2 s: a whole number of periods for 1, 4, 8, 20 Hz
    for (long k = 0; k < settle; ++k) w.step(std::sin(2 * std::numbers::pi * f * static_cast<double>(k) * dt));
    std::complex<double> acc = 0.0;
    for (long k = settle; k < settle + n; ++k) {
        const double t = static_cast<double>(k) * dt;
        const double y = w.step(std::sin(2 * std::numbers::pi * f * t));
        acc += y * std::exp(std::complex<double>(0.0, -2 * std::numbers::pi * f * t));
    }
    return 2.0 * std::abs(acc) / static_cast<double>(n);
}
}  // namespace

TEST_CASE("control/iso2631: analog Eq. (46) gains are the MODEL.md check values", "[control][iso2631]") {
    // MODEL.md §6: |W| = 0.456, 0.908, 1.069, 0.613 at 1, 4, 8, 20 Hz (3 significant digits).
    CHECK(Iso2631Filter::analog_gain(1.0) == Approx(0.456).epsilon(1e-3));
    CHECK(Iso2631Filter::analog_gain(4.0) == Approx(0.908).epsilon(1e-3));
    CHECK(Iso2631Filter::analog_gain(8.0) == Approx(1.069).epsilon(1e-3));
    CHECK(Iso2631Filter::analog_gain(20.0) == Approx(0.613).epsilon(1e-3));
    // At DC the numerator's constant term over the denominator's: 0.1446 / 21196.
    CHECK(Iso2631Filter::analog_gain(0.0) == Approx(0.1446 / 21196.0).epsilon(1e-12));
}

TEST_CASE("control/iso2631: sines through the digital filter at 1 kHz and 10 kHz", "[control][iso2631]") {
    // The bilinear transform maps analog w_a to digital w_d with w_a = 2 fs tan(w_d / (2 fs)):
    // at 20 Hz and 1 kHz, w_a / w_d - 1 = 1.3e-3, and |W| changes by less than that, so the
    // steady-state amplitude must match the analog gain within the 1 % MODEL.md allows.
    for (double fs : {1000.0, 10000.0}) {
        INFO("fs = " << fs);
        CHECK(measured_gain(1.0, fs) == Approx(0.456).epsilon(0.01));
        CHECK(measured_gain(4.0, fs) == Approx(0.908).epsilon(0.01));
        CHECK(measured_gain(8.0, fs) == Approx(1.069).epsilon(0.01));
        CHECK(measured_gain(20.0, fs) == Approx(0.613).epsilon(0.01));
    }
}

TEST_CASE("control/iso2631: reset clears the state, step does not allocate", "[control][iso2631]") {
    Iso2631Filter w(1000.0);
    suspd::test::NoAllocScope guard;
    for (int k = 0; k < 1000; ++k) w.step(1.0);
    w.reset();
    // A linear filter at rest maps a zero input to exactly zero.
    CHECK(w.step(0.0) == 0.0);
    REQUIRE(guard.allocations() == 0);
}

TEST_CASE("control/iso2631: invalid sample rate is rejected", "[control][iso2631]") {
    CHECK_THROWS_AS(Iso2631Filter(0.0), std::invalid_argument);
    CHECK_THROWS_AS(Iso2631Filter(std::nan("")), std::invalid_argument);
}
