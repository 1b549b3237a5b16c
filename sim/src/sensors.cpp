#include "suspd/sim/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

namespace suspd::sim {

SensorParams sensor_level(SensorLevel level) noexcept {
    SensorParams p{};  // the defaults are the bench level
    p.encoder_m_per_count = 1.0e-5;
    p.accel_noise_rms = 0.01;
    p.accel_bias = 0.0;
    p.accel_range = 49.05;        // 5 g
    p.ac_corner_hz = 0.5;
    p.accel_v_per_mps2 = 1.0 / 9.81;  // 1 V/g
    p.adc_bits = 16;
    p.adc_vmin = -10.0;
    p.adc_vmax = 10.0;
    switch (level) {
        case SensorLevel::Ideal:
            p.encoder_m_per_count = 1.0e-7;
            p.accel_noise_rms = 0.0;
            p.accel_range = 1.0e6;    // never clips
            p.ac_corner_hz = 0.0;     // DC-coupled
            p.adc_bits = 24;          // 1.2 uV steps: far below anything the paper resolves (and
                                      // maxdata + 1 still fits a 32-bit code)
            break;
        case SensorLevel::Bench:
            break;
        case SensorLevel::Stress:
            p.encoder_m_per_count = 1.0e-4;
            p.accel_noise_rms = 0.05;
            break;
    }
    return p;
}

bool parse_sensor_level(const char* s, SensorLevel& out) noexcept {
    if (s == nullptr) return false;
    if (std::strcmp(s, "ideal") == 0) out = SensorLevel::Ideal;
    else if (std::strcmp(s, "bench") == 0) out = SensorLevel::Bench;
    else if (std::strcmp(s, "stress") == 0) out = SensorLevel::Stress;
    else return false;
    return true;
}

// ---- Encoder ----

Encoder::Encoder(double m_per_count, int direction, std::uint32_t initial_count) noexcept
    : res_(m_per_count), dir_(direction >= 0 ? 1 : -1), initial_(initial_count) {}

std::uint32_t Encoder::counts(double x) const noexcept {
    double n = std::floor(x / res_);
    if (!std::isfinite(n)) n = 0.0;
    // Keep the conversion to int64 defined; beyond 2^62 counts the value is meaningless anyway.
    n = std::clamp(n, -0x1.0p62, 0x1.0p62);
    const auto c = static_cast<std::int64_t>(n) * dir_;
    // Unsigned arithmetic wraps modulo 2^64, and the cast to 32 bits keeps it modulo 2^32.
    return static_cast<std::uint32_t>(static_cast<std::uint64_t>(initial_) + static_cast<std::uint64_t>(c));
}

// ---- Accelerometer ----

Accelerometer::Accelerometer(const SensorParams& p, double fs) noexcept : p_(p), rng_(p.seed) {
    hp_ = p.ac_corner_hz > 0.0 && fs > 0.0;
    // Matched z-transform of s/(s + wc): pole at exp(-wc T), zero at z = 1.
    a_hp_ = hp_ ? std::exp(-2.0 * std::numbers::pi * p.ac_corner_hz / fs) : 0.0;
}

void Accelerometer::reset() noexcept {
    x_prev_ = 0.0;
    y_prev_ = 0.0;
    rng_ = Rng(p_.seed);
}

double Accelerometer::volts(double true_acc) noexcept {
    // The bias sits before the coupling capacitor, so it decays like any constant.
    const double x = std::isfinite(true_acc) ? true_acc + p_.accel_bias : x_prev_;
    double y = x;
    if (hp_) {
        // y[n] = a y[n-1] + x[n] - x[n-1]: a step of size A gives y[n] = A a^n = A exp(-2 pi fc n/fs).
        y = a_hp_ * y_prev_ + (x - x_prev_);
        y_prev_ = y;
    }
    x_prev_ = x;
    if (p_.accel_noise_rms != 0.0) y += p_.accel_noise_rms * rng_.gaussian();
    y = std::clamp(y, -p_.accel_range, p_.accel_range);
    return y * p_.accel_v_per_mps2;
}

// ---- Converter ----

Converter::Converter(int bits, double vmin, double vmax) noexcept : vmin_(vmin), vmax_(vmax) {
    const int b = std::clamp(bits, 1, 32);
    maxdata_ = static_cast<std::uint32_t>((std::uint64_t{1} << b) - 1U);
}

std::uint32_t Converter::code(double volts) const noexcept {
    const double m = static_cast<double>(maxdata_);
    const double x = (volts - vmin_) / (vmax_ - vmin_) * m;
    if (!(x > 0.0)) return 0;  // below range, or NaN
    if (x >= m) return maxdata_;
    return static_cast<std::uint32_t>(std::floor(x + 0.5));  // nearest code, ties up
}

double Converter::volts(std::uint32_t code) const noexcept {
    return vmin_ + static_cast<double>(code) * (vmax_ - vmin_) / static_cast<double>(maxdata_);
}

}  // namespace suspd::sim
