// Streaming metrics, MODEL.md §6 (control/include/suspd/control/metrics.hpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "suspd/control/metrics.hpp"

using namespace suspd::control;

namespace {
constexpr double kPi = std::numbers::pi;

MetricsSample acc_sample(double a) {
    MetricsSample s;
    s.acc = a;
    return s;
}

// A reference MTVV by brute force: the same filter, every whole 1 s window summed afresh.
double brute_mtvv(const std::vector<double>& acc, double fs, Weighting w) {
    WeightingFilter h(w, fs);
    std::vector<double> aw2;
    for (double a : acc) {
        const double y = h.step(a);
        aw2.push_back(y * y);
    }
    const auto L = static_cast<std::size_t>(std::lround(fs));
    double best = 0.0;
    for (std::size_t end = L; end <= aw2.size(); ++end) {
        double s = 0.0;
        for (std::size_t k = end - L; k < end; ++k) s += aw2[k];
        best = std::max(best, s);
    }
    return std::sqrt(best / static_cast<double>(L));
}
}  // namespace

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

TEST_CASE("control/metrics: the default weighting is Eq. (46), the others are chosen", "[control][metrics]") {
    CHECK(MetricsAccumulator(1000.0, 0.04).weighting() == Weighting::PaperEq46);
    CHECK(MetricsAccumulator(1000.0, 0.04, Weighting::Iso2631Wk).weighting() == Weighting::Iso2631Wk);
    // rms_acc_w with Wk at 6.3 Hz: |Wk| = 1.054 (Table 3), 200 s so the start is negligible.
    const double A = 2.0, fs = 1000.0;
    MetricsAccumulator m(fs, 0.04, Weighting::Iso2631Wk);
    for (int k = 0; k < 200000; ++k) m.add(acc_sample(A * std::sin(2 * kPi * 6.3 * k / fs)));
    CHECK(m.result().rms_acc_w == Approx(1.054 * A / std::sqrt(2.0)).epsilon(0.005));
}

TEST_CASE("control/metrics: crest factor of a sine is sqrt 2", "[control][metrics]") {
    // A sine stays a sine through a linear filter: at 6.3 Hz (Wk flat within 2 % over
    // 5-8 Hz) max|aw| / rms(aw) = sqrt 2. Switched on at once, the sine's start-up
    // transient overshoots by ~3 %; a 2 s raised-cosine fade-in avoids it, and over 300 s
    // the fade's missing energy (1.25 s worth) raises the ratio by only 0.2 %. Sampling
    // misses the crest by at most 1 - cos(pi f / fs) = 2e-4 at 1 kHz.
    for (Weighting w : {Weighting::PaperEq46, Weighting::Iso2631Wk, Weighting::Iso2631Wd}) {
        INFO(to_string(w));
        const double fs = 1000.0;
        MetricsAccumulator m(fs, 0.04, w);
        for (int k = 0; k < 300000; ++k) {
            const double t = k / fs;
            const double env = t < 2.0 ? 0.5 * (1.0 - std::cos(kPi * t / 2.0)) : 1.0;
            m.add(acc_sample(1.5 * env * std::sin(2 * kPi * 6.3 * t)));
        }
        CHECK(m.result().crest_factor == Approx(std::sqrt(2.0)).epsilon(0.005));
    }
}

TEST_CASE("control/metrics: VDV of a constant-amplitude sine is the closed form", "[control][metrics]") {
    // aw = Aw sin(w t) over T: the integral of sin^4 over whole periods is 3T/8, so
    // VDV = (3/8)^(1/4) Aw T^(1/4), Aw = |W(f)| A. 100 s of 8 Hz at 1 kHz (whole periods);
    // the transient (decay >= 1.78 1/s) and the digital/analog gain (< 0.1 %) stay well
    // inside 0.5 % (4 x 0.1 % on aw^4, a quarter of it on the VDV).
    for (Weighting w : {Weighting::PaperEq46, Weighting::Iso2631Wk, Weighting::Iso2631Wd}) {
        INFO(to_string(w));
        const double A = 3.0, f = 8.0, fs = 1000.0, T = 100.0;
        MetricsAccumulator m(fs, 0.04, w);
        const long n = std::lround(T * fs);
        for (long k = 0; k < n; ++k) m.add(acc_sample(A * std::sin(2 * kPi * f * static_cast<double>(k) / fs)));
        const double Aw = analog_gain(w, f) * A;
        CHECK(m.result().vdv == Approx(std::pow(3.0 / 8.0, 0.25) * Aw * std::pow(T, 0.25)).epsilon(0.005));
    }
}

TEST_CASE("control/metrics: MTVV of a burst is the RMS over the 1 s window holding it", "[control][metrics]") {
    // 10 s at 1 kHz, quiet but for a 0.5 s burst of 6 Hz (3 whole periods) at t = 4 s.
    // Every whole 1 s window that holds the burst and its ringing sums the same energy E,
    // so MTVV = sqrt(E / 1 s) ~ Aw sqrt(0.5 / 2), Aw = |Wk(6 Hz)| A. The burst's edges
    // spread its spectrum to where Wk is lower, which lowers E by a few %; the
    // brute-force reference (every window summed afresh) must agree to rounding.
    const double fs = 1000.0, A = 2.0;
    std::vector<double> acc(10000, 0.0);
    for (int k = 4000; k < 4500; ++k) acc[k] = A * std::sin(2 * kPi * 6.0 * (k - 4000) / fs);
    MetricsAccumulator m(fs, 0.04, Weighting::Iso2631Wk);
    for (double a : acc) m.add(acc_sample(a));
    const Metrics r = m.result();
    CHECK(r.mtvv == Approx(brute_mtvv(acc, fs, Weighting::Iso2631Wk)).epsilon(1e-9));
    CHECK(r.mtvv == Approx(analog_gain(Weighting::Iso2631Wk, 6.0) * A * std::sqrt(0.5 / 2.0)).epsilon(0.05));
    // The whole-run RMS spreads the same energy over 10 s: MTVV / rms = sqrt(10).
    CHECK(r.mtvv / r.rms_acc_w == Approx(std::sqrt(10.0)).epsilon(0.01));
}

TEST_CASE("control/metrics: MTVV of a run shorter than 1 s is its RMS", "[control][metrics]") {
    MetricsAccumulator m(1000.0, 0.04, Weighting::Iso2631Wk);
    for (int k = 0; k < 600; ++k) m.add(acc_sample(std::sin(2 * kPi * 6.3 * k / 1000.0)));
    CHECK(m.result().mtvv == m.result().rms_acc_w);
    CHECK(m.result().mtvv > 0.0);
}

TEST_CASE("control/metrics: the running sum does not drift", "[control][metrics]") {
    // 3 s loud (aw^2 ~ 1e6, window sums ~ 5e8), then 200 s quiet (window sums ~ 5e-4).
    // Updated by add-new/subtract-old alone, the sum would keep the loud part's rounding
    // (~ 5e8 x 1e-16 = 5e-8 per update, a random walk over 2e5 updates), a relative error
    // of 1e-4 or worse on the quiet window; refreshed at every wrap it carries no more
    // than one quiet window's own rounding. running_rms() is the last window's RMS.
    // 203000 samples end at a wrap; the next test ends mid-window.
    const double fs = 1000.0;
    MetricsAccumulator m(fs, 0.04, Weighting::Iso2631Wk);
    WeightingFilter h(Weighting::Iso2631Wk, fs);
    std::vector<double> last;  // aw^2 of the last second, summed afresh below
    for (int k = 0; k < 203000; ++k) {
        const double a = (k < 3000 ? 1000.0 : 1e-3) * std::sin(2 * kPi * 6.0 * k / fs);
        m.add(acc_sample(a));
        const double y = h.step(a);
        if (k >= 202000) last.push_back(y * y);
    }
    double sum = 0.0;
    for (double v : last) sum += v;
    CHECK(m.running_rms() == Approx(std::sqrt(sum / 1000.0)).epsilon(1e-9));
    // 6 whole periods in the window: the RMS of the steady sine, |Wk(6 Hz)| 1e-3 / sqrt 2.
    CHECK(m.running_rms() == Approx(analog_gain(Weighting::Iso2631Wk, 6.0) * 1e-3 / std::sqrt(2.0)).epsilon(0.002));
    // The MTVV is the loud part's.
    CHECK(m.result().mtvv > 100.0);
}

TEST_CASE("control/metrics: running_rms between wraps, reset is a fresh start", "[control][metrics]") {
    const double fs = 1000.0;
    MetricsAccumulator m(fs, 0.04, Weighting::Iso2631Wk), fresh(fs, 0.04, Weighting::Iso2631Wk);
    WeightingFilter h(Weighting::Iso2631Wk, fs);
    std::vector<double> aw2;
    for (int k = 0; k < 2500; ++k) m.add(acc_sample(50.0 * std::sin(2 * kPi * 3.0 * k / fs)));
    m.reset();
    CHECK(m.running_rms() == 0.0);
    CHECK(m.result().mtvv == 0.0);
    for (int k = 0; k < 3456; ++k) {  // ends mid-window
        const double a = std::sin(2 * kPi * 4.0 * k / fs) + 0.2 * std::sin(2 * kPi * 31.5 * k / fs);
        m.add(acc_sample(a));
        fresh.add(acc_sample(a));
        const double y = h.step(a);
        aw2.push_back(y * y);
    }
    double sum = 0.0;
    for (std::size_t k = aw2.size() - 1000; k < aw2.size(); ++k) sum += aw2[k];
    CHECK(m.running_rms() == Approx(std::sqrt(sum / 1000.0)).epsilon(1e-12));
    CHECK(m.result().mtvv == fresh.result().mtvv);
    CHECK(m.result().vdv == fresh.result().vdv);
}

TEST_CASE("control/metrics: the weighting's sample rate is checked at construction", "[control][metrics]") {
    CHECK_THROWS_AS(MetricsAccumulator(250.0, 0.04, Weighting::Iso2631Wk), std::invalid_argument);
    CHECK_THROWS_AS(MetricsAccumulator(100.0, 0.04, Weighting::Iso2631Wd), std::invalid_argument);
    CHECK_NOTHROW(MetricsAccumulator(100.0, 0.04, Weighting::PaperEq46));
    CHECK_THROWS_AS(MetricsAccumulator(0.0, 0.04, Weighting::PaperEq46), std::invalid_argument);
    CHECK_THROWS_AS(MetricsAccumulator(1000.0, -1.0, Weighting::Iso2631Wk), std::invalid_argument);
}

TEST_CASE("control/metrics: non-finite samples stay out of the shock figures", "[control][metrics]") {
    MetricsAccumulator m(1000.0, 0.04, Weighting::Iso2631Wk), ref(1000.0, 0.04, Weighting::Iso2631Wk);
    for (int k = 0; k < 3000; ++k) {
        const double a = std::sin(2 * kPi * 6.3 * k / 1000.0);
        m.add(acc_sample(a));
        ref.add(acc_sample(a));
        if (k % 100 == 0) m.add(acc_sample(std::nan("")));
        if (k % 333 == 0) m.add(acc_sample(INFINITY));
    }
    CHECK(m.rejected() == 30 + 10);
    CHECK(m.result().mtvv == ref.result().mtvv);
    CHECK(m.result().vdv == ref.result().vdv);
    CHECK(m.result().crest_factor == ref.result().crest_factor);
    CHECK(std::isfinite(m.result().vdv));
}
