// State estimation from the bench's sensors (MODEL.md §5): chassis position and
// velocity from the chassis encoder and the AC-coupled accelerometer; wheel
// velocity from the wheel encoder.
#pragma once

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
    StateEstimator(const EstimatorParams& p, double Ts);
    // \note Real-time safe.
    void reset(const Measurement& m) noexcept;
    // \note Real-time: part of the loop tick.
    Estimate update(const Measurement& m) noexcept;
    // Crossover frequency of the position/acceleration blend, Hz (for reports and tests).
    double crossover_hz() const noexcept;

private:
    struct Impl;
    // Fixed storage; no heap. Sized generously and checked by static_assert in the .cpp.
    alignas(16) unsigned char storage_[512];
    Impl& impl() noexcept;
    const Impl& impl() const noexcept;
};

}  // namespace suspd::control
