// Sensor models of the simulated bench (MODEL.md §5): what the card would see.
// \note Every per-sample method is real-time safe and deterministic for a seed.
#pragma once
#include <cstdint>

namespace suspd::sim {

enum class SensorLevel { Ideal, Bench, Stress };

struct SensorParams {
    double encoder_m_per_count = 1.0e-5;  // m/count (bench: 0.01 mm)
    double accel_noise_rms = 0.01;        // m/s^2, white, per sample
    double accel_bias = 0.0;              // m/s^2, before the AC coupling (so it decays)
    double accel_range = 49.05;           // m/s^2, the sensor/conditioner clips beyond (5 g)
    double ac_corner_hz = 0.5;            // Hz, first-order high-pass (0: DC-coupled)
    double accel_v_per_mps2 = 1.0 / 9.81; // V/(m/s^2): 352C03 x conditioner gain, 1 V/g
    double road_m_per_volt = 0.01;        // m/V of the road position signal
    // The analog input the accelerometer and road signals are read through (NI 6229 AI).
    int adc_bits = 16;
    double adc_vmin = -10.0, adc_vmax = 10.0;  // V
    std::uint64_t seed = 1;
};

// Named realism levels (MODEL.md §5):
//   ideal:  1e-7 m/count, no noise, no bias, DC-coupled, range 1e6 m/s^2, 24-bit ADC (for the paper);
//   bench:  1e-5 m/count, 0.01 m/s^2 RMS, 0.5 Hz AC coupling, 1 V/g, 5 g range, 16-bit ADC on +-10 V;
//   stress: as bench with 1e-4 m/count and 0.05 m/s^2 RMS.
SensorParams sensor_level(SensorLevel level) noexcept;
bool parse_sensor_level(const char* s, SensorLevel& out) noexcept;  // "ideal" | "bench" | "stress"

// Small, fast, seedable generator (xoshiro256** seeded through splitmix64) with a Gaussian
// (Box-Muller): next() and uniform() are bit-identical across compilers and standard
// libraries; gaussian() goes through libm's log, sin and cos.
class Rng {
public:
    explicit Rng(std::uint64_t seed) noexcept;
    std::uint64_t next() noexcept;
    double uniform() noexcept;   // [0, 1)
    double gaussian() noexcept;  // N(0, 1)

private:
    std::uint64_t s_[4];
    double spare_ = 0.0;
    bool has_spare_ = false;
};

// Quadrature encoder on a 32-bit counter: counts = direction * floor(x / res) + initial,
// wrapping modulo 2^32 as the NI counter register does. direction >= 0 counts up (+1),
// < 0 down (-1). \note counts() is real-time safe; a non-finite x reads as x = 0 and
// |x/res| is limited to 2^62 counts (it wraps modulo 2^32 anyway).
class Encoder {
public:
    Encoder(double m_per_count, int direction, std::uint32_t initial_count) noexcept;
    std::uint32_t counts(double x) const noexcept;

private:
    double res_;
    int dir_;
    std::uint32_t initial_;
};

// PCB 352C03 through its conditioner, per sample:
//   (true_acc + bias) -> first-order high-pass at ac_corner_hz (AC coupling; matched-z:
//   pole exp(-2 pi fc/fs), zero at DC, so a step decays exactly as exp(-2 pi fc t) at the
//   samples) -> + white noise (accel_noise_rms) -> clip to +-accel_range -> x accel_v_per_mps2.
// ac_corner_hz = 0 (or fs <= 0) is DC-coupled. The filter starts from rest at zero input, so
// a constant acceleration (or the bias) present from the first sample decays away.
class Accelerometer {
public:
    Accelerometer(const SensorParams& p, double fs) noexcept;
    // \note Real-time safe. Filter back to rest, noise generator back to its seed.
    void reset() noexcept;
    // \note Real-time safe. Call once per sample at fs. A non-finite input is taken as
    // "no change" (the previous input), so the filter state never becomes non-finite.
    double volts(double true_acc) noexcept;

private:
    SensorParams p_;
    double a_hp_ = 0.0;   // high-pass pole, exp(-2 pi fc / fs)
    bool hp_ = false;     // AC-coupled
    double x_prev_ = 0.0, y_prev_ = 0.0;
    Rng rng_;
};

// An n-bit converter over [vmin, vmax] (the NI 6229: 16 bits, +-10 V). Codes saturate.
// bits is clamped to [1, 32]; code(v) = round((v - vmin)/(vmax - vmin) maxdata), clamped to
// [0, maxdata] (NaN gives code 0); volts(c) = vmin + c (vmax - vmin)/maxdata.
// \note code() and volts() are real-time safe.
class Converter {
public:
    Converter(int bits, double vmin, double vmax) noexcept;
    std::uint32_t code(double volts) const noexcept;   // nearest code, clamped
    double volts(std::uint32_t code) const noexcept;   // nominal (uncalibrated) value
    std::uint32_t maxdata() const noexcept { return maxdata_; }

private:
    std::uint32_t maxdata_;
    double vmin_, vmax_;
};

}  // namespace suspd::sim
