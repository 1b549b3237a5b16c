// ISO 2631-1:1997 Annex A weightings Wk and Wd (control/src/iso2631.cpp) against the
// standard's Table 3, analog and digital, and the choice of weighting.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "no_alloc.hpp"
#include "suspd/control/iso2631.hpp"

using namespace suspd::control;

namespace {
constexpr double kPi = std::numbers::pi;

// ISO 2631-1:1997 Table 3 at the one-third-octave frequencies 0.5-80 Hz (nominal values,
// at which the table is computed), weighting factors x 1000.
constexpr double kFreq[] = {0.5, 0.63, 0.8, 1.0,  1.25, 1.6,  2.0,  2.5,  3.15, 4.0,  5.0, 6.3,
                            8.0, 10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0};
constexpr double kWk[] = {418, 459, 477, 482, 484, 494, 531, 631, 804, 967, 1039, 1054,
                          1036, 988, 902, 768, 636, 513, 405, 314, 246, 186, 132};
constexpr double kWd[] = {853, 944, 992, 1011, 1008, 968, 890, 776, 642, 512, 409, 323,
                          253, 202, 161, 125, 100, 80.0, 63.2, 49.4, 38.8, 29.5, 21.1};
static_assert(std::size(kFreq) == std::size(kWk) && std::size(kFreq) == std::size(kWd));

// Steady-state amplitude of the filter's response to sin(2 pi f t) at fs: let the transient
// die (slowest Annex A pole: the 0.4 Hz high-pass, decay 0.4 * 2 pi / sqrt2 = 1.78 1/s, so
// e^(-1.78 * 22) ~ 1e-17), then a least-squares fit of a sin + b cos over at least 2 s and
// 4 periods: exact for a pure sinusoid whatever the window, no whole-period bookkeeping.
double measured_gain(Weighting w, double f, double fs) {
    WeightingFilter h(w, fs);
    const long settle = std::lround(22.0 * fs);
    const long n = std::lround(std::fmax(2.0, 4.0 / f) * fs);
    const double dw = 2.0 * kPi * f / fs;
    for (long k = 0; k < settle; ++k) h.step(std::sin(dw * static_cast<double>(k)));
    double ss = 0, cc = 0, sc = 0, ys = 0, yc = 0;
    for (long k = settle; k < settle + n; ++k) {
        const double s = std::sin(dw * static_cast<double>(k)), c = std::cos(dw * static_cast<double>(k));
        const double y = h.step(s);
        ss += s * s;
        cc += c * c;
        sc += s * c;
        ys += y * s;
        yc += y * c;
    }
    const double det = ss * cc - sc * sc;
    const double a = (ys * cc - yc * sc) / det, b = (yc * ss - ys * sc) / det;
    return std::hypot(a, b);
}
}  // namespace

TEST_CASE("control/weighting: names round-trip, unknown words are refused", "[control][weighting]") {
    CHECK(std::string(to_string(Weighting::PaperEq46)) == "paper-eq46");
    CHECK(std::string(to_string(Weighting::Iso2631Wk)) == "iso2631-wk");
    CHECK(std::string(to_string(Weighting::Iso2631Wd)) == "iso2631-wd");
    for (Weighting w : {Weighting::PaperEq46, Weighting::Iso2631Wk, Weighting::Iso2631Wd}) {
        Weighting back = w == Weighting::PaperEq46 ? Weighting::Iso2631Wd : Weighting::PaperEq46;
        REQUIRE(parse_weighting(to_string(w), back));
        CHECK(back == w);
    }
    Weighting out = Weighting::Iso2631Wd;
    CHECK_FALSE(parse_weighting("wk", out));
    CHECK_FALSE(parse_weighting("ISO2631-WK", out));
    CHECK_FALSE(parse_weighting("", out));
    CHECK_FALSE(parse_weighting(nullptr, out));
    CHECK(out == Weighting::Iso2631Wd);  // untouched
}

TEST_CASE("control/weighting: analog Annex A Wk and Wd are Table 3 within 1 %", "[control][weighting]") {
    // Table 3 is Eq. (A.5) rounded to 3 digits: 0.5 units of the last digit is at most
    // 0.38 % (Wk at 80 Hz, 132), so 1 % leaves room only for a wrong formula or parameter.
    for (std::size_t i = 0; i < std::size(kFreq); ++i) {
        INFO("f = " << kFreq[i] << " Hz");
        CHECK(analog_gain(Weighting::Iso2631Wk, kFreq[i]) == Approx(kWk[i] / 1000.0).epsilon(0.01));
        CHECK(analog_gain(Weighting::Iso2631Wd, kFreq[i]) == Approx(kWd[i] / 1000.0).epsilon(0.01));
        // Tighter: within 0.3 %, a little more than the table's rounding (it says 484 at
        // 1.25 Hz and 768 at 16 Hz where Eq. (A.5) gives 484.55 and 768.70).
        CHECK(analog_gain(Weighting::Iso2631Wk, kFreq[i]) == Approx(kWk[i] / 1000.0).epsilon(0.003));
        CHECK(analog_gain(Weighting::Iso2631Wd, kFreq[i]) == Approx(kWd[i] / 1000.0).epsilon(0.004));
    }
    // Outside the band, Table 3's ends: Wk 31.2 at 0.1 Hz, 1.95 at 400 Hz (band limiting).
    CHECK(analog_gain(Weighting::Iso2631Wk, 0.1) * 1000.0 == Approx(31.2).margin(0.05));
    CHECK(analog_gain(Weighting::Iso2631Wk, 400.0) * 1000.0 == Approx(1.95).margin(0.005));
    // Eq. (46) is still what analog_gain(PaperEq46, f) gives (MODEL.md §6 check values).
    CHECK(analog_gain(Weighting::PaperEq46, 4.0) == Approx(0.908).epsilon(1e-3));
    CHECK(analog_gain(Weighting::PaperEq46, 4.0) == Iso2631Filter::analog_gain(4.0));
}

TEST_CASE("control/weighting: sines through the digital Wk and Wd match Table 3 within 1 %",
          "[control][weighting]") {
    for (double fs : {500.0, 1000.0, 10000.0, 20000.0}) {
        for (std::size_t i = 0; i < std::size(kFreq); ++i) {
            INFO("fs = " << fs << " Hz, f = " << kFreq[i] << " Hz");
            const double gk = measured_gain(Weighting::Iso2631Wk, kFreq[i], fs);
            const double gd = measured_gain(Weighting::Iso2631Wd, kFreq[i], fs);
            CHECK(gk == Approx(kWk[i] / 1000.0).epsilon(0.01));
            CHECK(gd == Approx(kWd[i] / 1000.0).epsilon(0.01));
            // The measured amplitude is the coefficients' response (a check of the
            // measurement and of digital_gain), and within 1 % of the analog filter.
            CHECK(gk == Approx(WeightingFilter(Weighting::Iso2631Wk, fs).digital_gain(kFreq[i])).epsilon(1e-6));
            CHECK(gk == Approx(analog_gain(Weighting::Iso2631Wk, kFreq[i])).epsilon(0.01));
            CHECK(gd == Approx(analog_gain(Weighting::Iso2631Wd, kFreq[i])).epsilon(0.01));
        }
    }
}

TEST_CASE("control/weighting: at the plant rate the digital filter is the analog one", "[control][weighting]") {
    // Warping shrinks as (f/fs)^2: at 10 kHz, 0.5-80 Hz is within 0.01 % of Eq. (A.5).
    for (Weighting w : {Weighting::Iso2631Wk, Weighting::Iso2631Wd}) {
        const WeightingFilter h(w, 10000.0);
        for (double f : kFreq) {
            INFO(to_string(w) << " f = " << f);
            CHECK(h.digital_gain(f) == Approx(analog_gain(w, f)).epsilon(1e-4));
        }
    }
}

TEST_CASE("control/weighting: paper-eq46 is Eq. (46) bit for bit", "[control][weighting]") {
    for (double fs : {1000.0, 10000.0}) {
        WeightingFilter w(Weighting::PaperEq46, fs);
        Iso2631Filter ref(fs);
        for (int k = 0; k < 20000; ++k) {
            const double x = std::sin(0.013 * k) + 0.3 * std::sin(0.71 * k) + (k % 97 == 0 ? 5.0 : 0.0);
            const double a = w.step(x), b = ref.step(x);
            if (a != b) FAIL("sample " << k << ": " << a << " != " << b);
        }
        CHECK(w.digital_gain(4.0) == Approx(0.908).epsilon(0.01));
    }
}

TEST_CASE("control/weighting: Eq. (46) against Wk, the errors the README quotes", "[control][weighting]") {
    // Eq. (46) / Wk - 1 at 2, 4, 80 Hz: +10.3 %, -6.1 %, +22.6 % (analog, both).
    auto err = [](double f) {
        return analog_gain(Weighting::PaperEq46, f) / analog_gain(Weighting::Iso2631Wk, f) - 1.0;
    };
    CHECK(err(2.0) == Approx(0.1027).margin(0.001));
    CHECK(err(4.0) == Approx(-0.0614).margin(0.001));
    CHECK(err(80.0) == Approx(0.2263).margin(0.001));
}

TEST_CASE("control/weighting: Wk and Wd need fs >= 500 Hz, Eq. (46) any fs > 0", "[control][weighting]") {
    CHECK(min_sample_rate(Weighting::Iso2631Wk) == 500.0);
    CHECK(min_sample_rate(Weighting::PaperEq46) == 0.0);
    CHECK_THROWS_AS(WeightingFilter(Weighting::Iso2631Wk, 499.0), std::invalid_argument);
    CHECK_THROWS_AS(WeightingFilter(Weighting::Iso2631Wd, 200.0), std::invalid_argument);
    CHECK_THROWS_WITH(WeightingFilter(Weighting::Iso2631Wk, 250.0),
                      Catch::Contains("iso2631-wk needs fs >= 500 Hz, got 250"));
    CHECK_THROWS_AS(WeightingFilter(Weighting::Iso2631Wk, std::nan("")), std::invalid_argument);
    CHECK_THROWS_AS(WeightingFilter(Weighting::PaperEq46, 0.0), std::invalid_argument);
    CHECK_NOTHROW(WeightingFilter(Weighting::PaperEq46, 100.0));
    CHECK_NOTHROW(WeightingFilter(Weighting::Iso2631Wk, 500.0));
    CHECK(WeightingFilter(Weighting::Iso2631Wk, 1000.0).sections() == 4);
    CHECK(WeightingFilter(Weighting::Iso2631Wd, 1000.0).sections() == 3);  // no upward step
}

TEST_CASE("control/weighting: step does not allocate, reset clears the state", "[control][weighting]") {
    for (Weighting w : {Weighting::PaperEq46, Weighting::Iso2631Wk, Weighting::Iso2631Wd}) {
        WeightingFilter h(w, 1000.0);
        suspd::test::NoAllocScope guard;
        for (int k = 0; k < 1000; ++k) h.step(1.0);
        h.reset();
        CHECK(h.step(0.0) == 0.0);  // at rest, zero in, exactly zero out
        REQUIRE(guard.allocations() == 0);
    }
}
