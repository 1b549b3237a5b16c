// State estimation from the bench's sensors (MODEL.md §5): chassis position and
// velocity from the chassis encoder and the AC-coupled accelerometer; wheel
// velocity from the wheel encoder.
//
// Chassis: a discrete Kalman filter with the STEADY-STATE gain (computed once at
// construction), driven by the accelerometer as its input and corrected by the encoder.
//   2 states [x1, x2]:     x1' = x2, x2' = a_m
//   3 states [x1, x2, b]:  x1' = x2, x2' = a_m + b, b' = wc a_m   (model_ac_coupling)
// where a_m is the measured acceleration. In the 3-state model b is the low-frequency part
// the accelerometer's first-order high-pass (corner wc = 2 pi ac_corner_hz) removed: with
// a_m = s/(s + wc) a, b = a - a_m obeys b' = wc a_m exactly, so the estimator restores the
// missing DC instead of trusting the encoder for it.
// The acceleration is interpolated linearly between samples (first-order hold; exact
// discretisation, the state matrix is nilpotent). Process noise Q = accel_noise^2 G G^T
// (G the zero-order-hold input vector), measurement noise R = position_noise^2.
// Wheel: x4 = backward difference of the wheel encoder through a first-order low-pass
// (time constant wheel_velocity_tau, exact discretisation). x3 and zr are passed through.
#pragma once
#include <Eigen/Core>

namespace suspd::control {

struct EstimatorParams {
    // Kalman filter on [x1, x2] (optionally + the accelerometer's high-pass state),
    // process noise from the accelerometer, measurement noise from the encoder.
    double accel_noise = 0.05;       // m/s^2 RMS per sample, drives process noise
    double position_noise = 1.0e-5;  // m RMS, encoder measurement noise
    bool model_ac_coupling = false;  // add a third state for the accelerometer's high-pass
    double ac_corner_hz = 0.5;       // Hz, the accelerometer chain's high-pass corner
    double wheel_velocity_tau = 0.002;  // s, low-pass on the wheel encoder's difference
};

// Engineering-unit measurements of one tick.
struct Measurement {
    double x1 = 0.0;   // m, chassis encoder
    double x3 = 0.0;   // m, wheel encoder
    double zr = 0.0;   // m, road encoder
    double acc = 0.0;  // m/s^2, accelerometer
};

struct Estimate {
    double x1 = 0.0, x2 = 0.0, x3 = 0.0, x4 = 0.0;
    double zr = 0.0;
    bool ok = true;  // false: non-finite input or state; the previous state is kept
};

class StateEstimator {
public:
    // \note Not real-time safe (computes the steady-state gain). Ts in seconds.
    // Throws std::invalid_argument on non-finite or non-positive noise, corner or Ts, or a
    // negative tau.
    StateEstimator(const EstimatorParams& p, double Ts);
    // x1 = encoder, x2 = 0, b = 0, x4 = 0; the sample becomes the "previous" one.
    // \note Real-time safe.
    void reset(const Measurement& m) noexcept;
    // One period after the previous reset()/update(); except that the first call after
    // reset() with exactly the reset measurement is that same sample (no time passes).
    // \note Real-time: part of the loop tick.
    Estimate update(const Measurement& m) noexcept;
    // Crossover frequency of the position/acceleration blend, Hz (for reports and tests):
    // the -3 dB frequency of the encoder's path into the VELOCITY estimate, normalised by
    // an ideal differentiator: the lowest f with |X2^(f) / (j 2 pi f X1(f))| = 1/sqrt(2).
    // Below it x2 comes mostly from the differentiated encoder, above it from the
    // integrated accelerometer. For the 2-state filter this is close to
    // sqrt(accel_noise / position_noise) / (2 pi) (11.25 Hz for the defaults).
    // Computed at construction from the steady-state gain; capped at the Nyquist frequency.
    double crossover_hz() const noexcept { return crossover_hz_; }

    // Steady-state Kalman gain (the third entry is 0 without the AC-coupling state).
    const Eigen::Vector3d& gain() const noexcept { return K_; }
    int states() const noexcept { return p_.model_ac_coupling ? 3 : 2; }
    const EstimatorParams& params() const noexcept { return p_; }
    // The estimated low-frequency acceleration the high-pass removed (b; 0 with 2 states).
    double accel_correction() const noexcept { return xhat_(2); }

private:
    EstimatorParams p_;
    double Ts_;
    // x^_k = F x^_{k-1} + G_prev a_{k-1} + G_now a_k, then + K (z_k - x^_k(0)).
    Eigen::Matrix3d F_;
    Eigen::Vector3d G_prev_, G_now_, K_;
    double wheel_lp_ = 0.0;  // e^(-Ts/tau)
    double crossover_hz_ = 0.0;
    // State (committed only when finite).
    Eigen::Vector3d xhat_ = Eigen::Vector3d::Zero();
    double acc_prev_ = 0.0;
    double x3_prev_ = 0.0;
    double x4_ = 0.0;
    bool fresh_ = true;  // no update since reset()
    Estimate last_{};
};

}  // namespace suspd::control
