// State estimator, MODEL.md §5 (control/include/suspd/control/estimator.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <numbers>

#include "suspd/control/estimator.hpp"

using namespace suspd::control;

namespace {
constexpr double kPi = std::numbers::pi;

// Chassis motion x1 = A sin(w t); the accelerometer reads -A w^2 sin(w t) through an optional
// first-order high-pass s/(s + wc) in its steady state (the sensor has been on for long):
//   gain w / sqrt(w^2 + wc^2), phase lead atan(wc / w).
struct SineMotion {
    double A = 0.01, f = 2.0, ac_corner_hz = 0.0;
    double w() const { return 2 * kPi * f; }
    double x1(double t) const { return A * std::sin(w() * t); }
    double x2(double t) const { return A * w() * std::cos(w() * t); }
    double acc(double t) const {
        const double a = A * w() * w();
        if (ac_corner_hz <= 0.0) return -a * std::sin(w() * t);
        const double wc = 2 * kPi * ac_corner_hz;
        return -a * w() / std::hypot(w(), wc) * std::sin(w() * t + std::atan(wc / w()));
    }
    Measurement at(double t) const {
        Measurement m;
        m.x1 = x1(t);
        m.acc = acc(t);
        return m;
    }
};

// rms(x2^ - x2) / rms(x2) over [t0, t1) after starting from reset at t = 0.
double velocity_error_ratio(StateEstimator& est, const SineMotion& mo, double Ts, double t0, double t1) {
    est.reset(mo.at(0.0));
    double se = 0.0, sx = 0.0;
    const long n = std::lround(t1 / Ts);
    for (long k = 1; k < n; ++k) {
        const double t = static_cast<double>(k) * Ts;
        const Estimate e = est.update(mo.at(t));
        if (t >= t0) {
            se += (e.x2 - mo.x2(t)) * (e.x2 - mo.x2(t));
            sx += mo.x2(t) * mo.x2(t);
        }
    }
    return std::sqrt(se / sx);
}

// Continuous steady-state Kalman filter for a double integrator driven by white acceleration
// noise (density q = sa^2 Ts) and read by position (density r = sp^2 Ts):
//   x^2 = [k2 s / D] x1 + [s (s + k1) / D] (a / s),  D = s^2 + k1 s + k2,
//   k2 = wn^2, k1 = sqrt(2) wn, wn = (q / r)^(1/4) = sqrt(sa / sp).
// With the accelerometer high-passed, a_m = s/(s+wc) a, the velocity error is
//   x^2 - x2 = -(wc / (s + wc)) * s (s + k1) / D * x2.
double predicted_ac_error(double sa, double sp, double f, double ac_hz) {
    using C = std::complex<double>;
    const double wn = std::sqrt(sa / sp), k1 = std::sqrt(2.0) * wn, k2 = wn * wn;
    const C s(0.0, 2 * kPi * f);
    const double wc = 2 * kPi * ac_hz;
    return std::abs(wc / (s + wc) * s * (s + k1) / (s * s + k1 * s + k2));
}
}  // namespace

TEST_CASE("control/estimator: default crossover is 10-20 Hz, near sqrt(sa/sp)/(2 pi)", "[control][estimator]") {
    // sqrt(0.05 / 1e-5) = 70.71 rad/s = 11.25 Hz (continuous limit of the 2-state filter,
    // where the encoder's path into x2 is the Butterworth k2 / D with its -3 dB at wn).
    for (double Ts : {1e-3, 1e-4}) {
        const StateEstimator est(EstimatorParams{}, Ts);
        INFO("Ts = " << Ts << ", crossover = " << est.crossover_hz());
        CHECK(est.crossover_hz() >= 10.0);
        CHECK(est.crossover_hz() <= 20.0);
        CHECK(est.crossover_hz() == Approx(std::sqrt(0.05 / 1e-5) / (2 * kPi)).epsilon(0.05));
        CHECK(est.states() == 2);
        CHECK(est.gain()(2) == 0.0);
    }
}

TEST_CASE("control/estimator: ideal sensors, sine motion: x2 converges to the true velocity", "[control][estimator]") {
    // With exact measurements the only model error is the first-order hold of a sine over one
    // period (relative (w Ts)^2 / 12 ~ 1e-5 per step, filtered); the reset transient (x2 = 0)
    // decays as e^(-wn t / sqrt 2) = e^(-50 t). After 1 s, |x2^ - x2| must be below 1e-4 of
    // the velocity amplitude A w = 0.1257 m/s.
    const double Ts = 1e-3;
    const SineMotion mo;
    StateEstimator est(EstimatorParams{}, Ts);
    est.reset(mo.at(0.0));
    double worst = 0.0, worst_x1 = 0.0;
    for (int k = 1; k <= 3000; ++k) {
        const double t = k * Ts;
        const Estimate e = est.update(mo.at(t));
        REQUIRE(e.ok);
        if (t >= 1.0) {
            worst = std::fmax(worst, std::fabs(e.x2 - mo.x2(t)));
            worst_x1 = std::fmax(worst_x1, std::fabs(e.x1 - mo.x1(t)));
        }
    }
    CHECK(worst <= 1e-4 * mo.A * mo.w());
    CHECK(worst_x1 <= 1e-6 * mo.A);
}

TEST_CASE("control/estimator: AC-coupled accelerometer at the default crossover still tracks 2 Hz", "[control][estimator]") {
    // predicted_ac_error(0.05, 1e-5, 2 Hz, 0.5 Hz) = 0.2425 * 0.2532 = 0.0614: the encoder
    // carries 2 Hz well above the high-pass, so x2 is within about 6 % (the discrete filter's
    // gains differ slightly from the continuous ones: 5 % tolerance on the prediction).
    const double Ts = 1e-3;
    SineMotion mo;
    mo.ac_corner_hz = 0.5;
    StateEstimator est(EstimatorParams{}, Ts);
    const double ratio = velocity_error_ratio(est, mo, Ts, 10.0, 15.0);
    const double predicted = predicted_ac_error(0.05, 1e-5, 2.0, 0.5);
    CHECK(predicted == Approx(0.0614).epsilon(0.01));
    CHECK(ratio == Approx(predicted).epsilon(0.05));

    SECTION("the third state removes the AC-coupling error") {
        EstimatorParams p;
        p.model_ac_coupling = true;
        p.ac_corner_hz = 0.5;
        StateEstimator est3(p, Ts);
        CHECK(est3.states() == 3);
        // b' = wc a_m is the high-pass's exact inverse, so only the hold error remains.
        CHECK(velocity_error_ratio(est3, mo, Ts, 10.0, 15.0) < 1e-3);
    }
}

TEST_CASE("control/estimator: at a 1 Hz crossover only the third state makes it usable", "[control][estimator]") {
    // sp = sa / (2 pi 1 Hz)^2 puts wn at 1 Hz. Without the AC model the velocity error at 2 Hz
    // is predicted_ac_error = 0.2425 * 1.188 = 0.288 (MODEL.md §5: "markedly worse");
    // with the third state it vanishes again.
    const double Ts = 1e-3;
    SineMotion mo;
    mo.ac_corner_hz = 0.5;
    EstimatorParams p;
    p.position_noise = p.accel_noise / std::pow(2 * kPi * 1.0, 2);
    StateEstimator est2(p, Ts);
    CHECK(est2.crossover_hz() == Approx(1.0).epsilon(0.05));
    const double predicted = predicted_ac_error(p.accel_noise, p.position_noise, 2.0, 0.5);
    CHECK(velocity_error_ratio(est2, mo, Ts, 20.0, 30.0) == Approx(predicted).epsilon(0.05));

    p.model_ac_coupling = true;
    StateEstimator est3(p, Ts);
    CHECK(velocity_error_ratio(est3, mo, Ts, 20.0, 30.0) < 0.01);
}

TEST_CASE("control/estimator: wheel velocity from the encoder's low-passed difference", "[control][estimator]") {
    // x3 = R t: the backward difference is exactly R; the low-pass from x4 = 0 gives
    //   x4_k = R (1 - b^k), b = e^(-Ts / tau) = e^(-0.5).
    const double Ts = 1e-3, R = 0.2;
    EstimatorParams p;
    p.wheel_velocity_tau = 2e-3;
    StateEstimator est(p, Ts);
    Measurement m;
    est.reset(m);
    const double b = std::exp(-0.5);
    for (int k = 1; k <= 10; ++k) {
        m.x3 = R * k * Ts;
        m.zr = 0.001 * k;
        const Estimate e = est.update(m);
        CHECK(e.x4 == Approx(R * (1 - std::pow(b, k))).epsilon(1e-9));
        CHECK(e.x3 == m.x3);  // passed through
        CHECK(e.zr == m.zr);
    }
}

TEST_CASE("control/estimator: non-finite input keeps the state, reset sample is not a period", "[control][estimator]") {
    const double Ts = 1e-3;
    const SineMotion mo;
    StateEstimator a(EstimatorParams{}, Ts), b(EstimatorParams{}, Ts);
    a.reset(mo.at(0.0));
    b.reset(mo.at(0.0));
    // The reset sample fed again is that same sample: x1 = encoder, x2 = 0.
    const Estimate e0 = b.update(mo.at(0.0));
    CHECK(e0.x1 == mo.x1(0.0));
    CHECK(e0.x2 == 0.0);
    for (int k = 1; k <= 50; ++k) {
        a.update(mo.at(k * Ts));
        b.update(mo.at(k * Ts));
    }
    Measurement bad = mo.at(51 * Ts);
    bad.acc = std::nan("");
    const Estimate eb = b.update(bad);
    CHECK_FALSE(eb.ok);
    bad = mo.at(51 * Ts);
    bad.x1 = INFINITY;
    CHECK_FALSE(b.update(bad).ok);
    const Estimate ea = a.update(mo.at(51 * Ts));
    const Estimate eb2 = b.update(mo.at(51 * Ts));
    CHECK(eb2.ok);
    CHECK(eb2.x1 == ea.x1);
    CHECK(eb2.x2 == ea.x2);
}

TEST_CASE("control/estimator: invalid parameters are refused", "[control][estimator]") {
    EstimatorParams p;
    p.accel_noise = 0.0;
    CHECK_THROWS_AS(StateEstimator(p, 1e-3), std::invalid_argument);
    CHECK_THROWS_AS(StateEstimator(EstimatorParams{}, -1e-3), std::invalid_argument);
    p = EstimatorParams{};
    p.model_ac_coupling = true;
    p.ac_corner_hz = std::nan("");
    CHECK_THROWS_AS(StateEstimator(p, 1e-3), std::invalid_argument);
}
