#include "suspd/control/estimator.hpp"

#include <cmath>
#include <numbers>

#include "require.hpp"
#include "suspd/control/kalman.hpp"

namespace suspd::control {

namespace {

const char* check_params(const EstimatorParams& p) noexcept {
    if (!std::isfinite(p.accel_noise) || p.accel_noise <= 0.0)
        return "accel_noise must be finite and > 0";
    if (!std::isfinite(p.position_noise) || p.position_noise <= 0.0)
        return "position_noise must be finite and > 0";
    if (p.model_ac_coupling && (!std::isfinite(p.ac_corner_hz) || p.ac_corner_hz <= 0.0))
        return "ac_corner_hz must be finite and > 0";
    if (!std::isfinite(p.wheel_velocity_tau) || p.wheel_velocity_tau < 0.0)
        return "wheel_velocity_tau must be finite and >= 0";
    return nullptr;
}

// The filter of one model size, before it is embedded in the 3-state storage.
template <int N>
struct Design {
    KfMat<N> F;
    KfVec<N> G_prev, G_now, K;
    double crossover_hz = 0.0;
};

// Lowest f with |X2^/(j w X1)| = 1/sqrt(2): scan upwards on a log grid, then bisect.
template <int N>
double velocity_crossover_hz(const KfMat<N>& M, const KfVec<N>& K, double T) {
    const double nyquist = 0.5 / T;
    const double target = 1.0 / std::sqrt(2.0);
    auto ratio = [&](double f) {
        const double w = 2.0 * std::numbers::pi * f;
        return std::abs(measurement_response<N>(M, K, 1, w, T)) / w;
    };
    double lo = 1e-3;
    if (ratio(lo) < target) return lo;
    double hi = lo;
    while (true) {
        hi = lo * 1.02;
        if (hi >= nyquist) return nyquist;
        if (ratio(hi) < target) break;
        lo = hi;
    }
    for (int i = 0; i < 80; ++i) {
        const double mid = std::sqrt(lo * hi);
        (ratio(mid) < target ? hi : lo) = mid;
    }
    return std::sqrt(lo * hi);
}

// Continuous model x' = A x + Bc a_m, z = x1; A is nilpotent (A^3 = 0), so the matrix
// exponential and its integrals are finite sums:
//   F = e^(A T) = I + A T + A^2 T^2/2
//   Phi = int_0^T e^(A r) dr = I T + A T^2/2 + A^2 T^3/6        (zero-order hold: Phi Bc)
//   J   = int_0^T r e^(A r) dr = I T^2/2 + A T^3/3 + A^2 T^4/8
// First-order hold a(s) = a_{k-1} + (a_k - a_{k-1}) s/T over the period:
//   x_k = F x_{k-1} + (Phi - J/T) Bc a_k + (J/T) Bc a_{k-1}.
template <int N>
Design<N> design(const KfMat<N>& A, const KfVec<N>& Bc, double T, const EstimatorParams& p) {
    const KfMat<N> I = KfMat<N>::Identity();
    const KfMat<N> A2 = A * A;
    Design<N> d;
    d.F = I + A * T + A2 * (T * T / 2.0);
    const KfMat<N> Phi = I * T + A * (T * T / 2.0) + A2 * (T * T * T / 6.0);
    const KfMat<N> J = I * (T * T / 2.0) + A * (T * T * T / 3.0) + A2 * (T * T * T * T / 8.0);
    const KfVec<N> G_zoh = Phi * Bc;
    d.G_now = (Phi - J / T) * Bc;
    d.G_prev = G_zoh - d.G_now;

    const KfMat<N> Q = (p.accel_noise * p.accel_noise) * (G_zoh * G_zoh.transpose());
    KfRow<N> H = KfRow<N>::Zero();
    H(0) = 1.0;
    d.K = steady_state_kalman_gain<N>(d.F, Q, H, p.position_noise * p.position_noise);
    const KfMat<N> M = (I - d.K * H) * d.F;
    d.crossover_hz = velocity_crossover_hz<N>(M, d.K, T);
    return d;
}

}  // namespace

StateEstimator::StateEstimator(const EstimatorParams& p, double Ts) : p_(p), Ts_(Ts) {
    detail::require(check_params(p), "StateEstimator");
    detail::require(detail::check_period(Ts), "StateEstimator");

    F_.setIdentity();
    G_prev_.setZero();
    G_now_.setZero();
    K_.setZero();
    if (p.model_ac_coupling) {
        const double wc = 2.0 * std::numbers::pi * p.ac_corner_hz;
        KfMat<3> A = KfMat<3>::Zero();
        A(0, 1) = 1.0;  // x1' = x2
        A(1, 2) = 1.0;  // x2' = a_m + b
        const KfVec<3> Bc(0.0, 1.0, wc);  // b' = wc a_m
        const Design<3> d = design<3>(A, Bc, Ts, p);
        F_ = d.F;
        G_prev_ = d.G_prev;
        G_now_ = d.G_now;
        K_ = d.K;
        crossover_hz_ = d.crossover_hz;
    } else {
        KfMat<2> A = KfMat<2>::Zero();
        A(0, 1) = 1.0;
        const KfVec<2> Bc(0.0, 1.0);
        const Design<2> d = design<2>(A, Bc, Ts, p);
        // Embed: the third state stays at 0 (no dynamics, no input, no gain).
        F_.topLeftCorner<2, 2>() = d.F;
        G_prev_.head<2>() = d.G_prev;
        G_now_.head<2>() = d.G_now;
        K_.head<2>() = d.K;
        crossover_hz_ = d.crossover_hz;
    }
    wheel_lp_ = p.wheel_velocity_tau > 0.0 ? std::exp(-Ts / p.wheel_velocity_tau) : 0.0;
    reset(Measurement{});
}

void StateEstimator::reset(const Measurement& m) noexcept {
    const auto or_zero = [](double v) { return std::isfinite(v) ? v : 0.0; };
    xhat_ = Eigen::Vector3d(or_zero(m.x1), 0.0, 0.0);
    acc_prev_ = or_zero(m.acc);
    x3_prev_ = or_zero(m.x3);
    x4_ = 0.0;
    fresh_ = true;
    last_ = Estimate{xhat_(0), 0.0, x3_prev_, 0.0, or_zero(m.zr), true};
}

Estimate StateEstimator::update(const Measurement& m) noexcept {
    const bool input_ok = std::isfinite(m.x1) && std::isfinite(m.x3) && std::isfinite(m.zr) &&
                          std::isfinite(m.acc);
    if (input_ok && fresh_ && m.x1 == xhat_(0) && m.acc == acc_prev_ && m.x3 == x3_prev_) {
        fresh_ = false;  // the reset sample itself
        last_.zr = m.zr;
        return last_;
    }
    if (input_ok) {
        // Predict with the accelerometer as input (first-order hold), correct with the encoder.
        const Eigen::Vector3d pred = F_ * xhat_ + G_prev_ * acc_prev_ + G_now_ * m.acc;
        const Eigen::Vector3d next = pred + K_ * (m.x1 - pred(0));
        // Wheel: low-passed backward difference.
        const double x4 = wheel_lp_ * x4_ + (1.0 - wheel_lp_) * ((m.x3 - x3_prev_) / Ts_);
        if (next.allFinite() && std::isfinite(x4)) {
            xhat_ = next;
            acc_prev_ = m.acc;
            x3_prev_ = m.x3;
            x4_ = x4;
            fresh_ = false;
            last_ = Estimate{next(0), next(1), m.x3, x4, m.zr, true};
            return last_;
        }
    }
    Estimate kept = last_;
    kept.ok = false;
    return kept;
}

}  // namespace suspd::control
