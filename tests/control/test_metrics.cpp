// Streaming metrics, MODEL.md §6 (control/include/suspd/control/metrics.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "suspd/control/metrics.hpp"

using namespace suspd::control;

namespace {
constexpr double kPi = std::numbers::pi;
}

TEST_CASE("control/metrics: rms and peaks of known signals, fractions", "[control][metrics]") {
    // acc = A sin(2 pi t) at 1 kHz for 10 s (10000 samples, whole periods):
    //   sum sin^2(2 pi k / 1000) = N / 2 exactly, so rms = A / sqrt 2; sample 250 is the crest.
    // x1 = 0.02 cos(2 pi t) -> peak 0.02; deflection 0.01 sin -> peak_rsd = 0.01 / xR = 0.25;
    // Ft = 300 sin with static load 355 N -> peak_rtf = 300 / 355.
    // Every 4th sample saturated -> 0.25; every 10th lifted off -> 0.1.
    const double A = 1.5, xR = 0.04, fs = 1000.0;
    MetricsAccumulator m(fs, xR);
    const int N = 10000;
    for (int k = 0; k < N; ++k) {
        const double t = k / fs;
        MetricsSample s;
        s.acc = A * std::sin(2 * kPi * t);
        s.x1 = 0.02 * std::cos(2 * kPi * t);
        s.deflection = 0.01 * std::sin(2 * kPi * t);
        s.tire_force = 300.0 * std::sin(2 * kPi * t);
        s.static_load = 355.0;
        s.saturated = (k % 4) == 0;
        s.liftoff = (k % 10) == 0;
        m.add(s);
    }
    const Metrics r = m.result();
    CHECK(m.samples() == N);
    CHECK(m.rejected() == 0);
    CHECK(r.rms_acc == Approx(A / std::sqrt(2.0)).epsilon(1e-12));
    CHECK(r.peak_acc == Approx(A).epsilon(1e-12));
    CHECK(r.peak_x1 == Approx(0.02).epsilon(1e-12));
    CHECK(r.peak_rsd == Approx(0.01 / xR).epsilon(1e-12));
    CHECK(r.peak_rtf == Approx(300.0 / 355.0).epsilon(1e-12));
    CHECK(r.sat_frac == Approx(0.25));
    CHECK(r.liftoff_frac == Approx(0.1));
}

TEST_CASE("control/metrics: weighted rms is the ISO gain times the rms", "[control][metrics]") {
    // A 4 Hz sine through Eq. (46): steady-state amplitude |W(4 Hz)| = 0.908 of the input, so
    // rms_w = 0.908 A / sqrt 2. The start-up transient (slowest pole 1.58 1/s) adds energy
    // of order 1 % of one second's worth; over 200 s it moves rms_w by well under 0.5 %.
    const double A = 2.0, fs = 1000.0;
    MetricsAccumulator m(fs, 0.04);
    for (int k = 0; k < 200000; ++k) {
        MetricsSample s;
        s.acc = A * std::sin(2 * kPi * 4.0 * k / fs);
        m.add(s);
    }
    CHECK(m.result().rms_acc_w == Approx(0.908 * A / std::sqrt(2.0)).epsilon(0.005));
}

TEST_CASE("control/metrics: non-finite samples are counted, not accumulated", "[control][metrics]") {
    MetricsAccumulator m(1000.0, 0.04);
    CHECK(m.result().rms_acc == 0.0);  // empty: all zero
    MetricsSample s;
    s.acc = 3.0;
    m.add(s);
    s.acc = std::nan("");
    m.add(s);
    s.acc = 1.0;
    s.static_load = 0.0;  // RTF undefined
    m.add(s);
    s.static_load = 1.0;
    s.deflection = INFINITY;
    m.add(s);
    CHECK(m.samples() == 1);
    CHECK(m.rejected() == 3);
    CHECK(m.result().rms_acc == Approx(3.0));
    CHECK(m.result().peak_acc == Approx(3.0));
    m.reset();
    CHECK(m.samples() == 0);
    CHECK(m.rejected() == 0);
    CHECK(m.result().peak_acc == 0.0);
    CHECK_THROWS_AS(MetricsAccumulator(1000.0, 0.0), std::invalid_argument);
}
