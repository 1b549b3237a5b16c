// ISO 2631 frequency weightings: the paper's 4th-order approximation, Eq. (46), and the
// exact Wk / Wd of ISO 2631-1:1997 Annex A, each discretised by the bilinear transform.
#pragma once
#include <array>
#include <cstddef>

namespace suspd::control {

// Which frequency weighting rms_acc_w, crest_factor, mtvv and vdv use (`metrics.weighting`).
enum class Weighting : unsigned char {
    PaperEq46,  // "paper-eq46": the paper's 4th-order approximation, Eq. (46)
    Iso2631Wk,  // "iso2631-wk": ISO 2631-1:1997 Annex A, Wk (vertical, seated)
    Iso2631Wd,  // "iso2631-wd": ISO 2631-1:1997 Annex A, Wd (horizontal)
};
const char* to_string(Weighting w) noexcept;
// Accepts exactly the to_string() words; false (out untouched) otherwise.
bool parse_weighting(const char* s, Weighting& out) noexcept;
// "paper-eq46, iso2631-wk, iso2631-wd": for error messages and help texts.
inline constexpr const char* kWeightingNames[] = {"paper-eq46", "iso2631-wk", "iso2631-wd"};

class Iso2631Filter {
public:
    explicit Iso2631Filter(double fs);  // fs in Hz
    void reset() noexcept;
    // \note Real-time safe.
    double step(double x) noexcept;
    // |W(j 2 pi f)| of the continuous Eq. (46), for tests and reports.
    static double analog_gain(double f_hz) noexcept;

private:
    friend class WeightingFilter;  // reads sos_ for its digital_gain()
    // Two second-order sections (transposed direct form II).
    struct Biquad { double b0, b1, b2, a1, a2, z1, z2; };
    std::array<Biquad, 2> sos_{};
};

// |H(j 2 pi f)| of the continuous weighting: Eq. (46) for PaperEq46, ISO 2631-1 Annex A
// Eq. (A.5) (band limiting, a-v transition and upward step together) for Wk and Wd.
double analog_gain(Weighting w, double f_hz) noexcept;

// The lowest sample rate WeightingFilter accepts for `w` (Hz). Annex A: 500 Hz, the lowest
// rate at which the digital filter stays within 1 % of Eq. (A.5) over 0.5-80 Hz (the
// f2 = 100 Hz band limit needs fs > 200 Hz to exist at all, and the bilinear's frequency
// warping near 80 Hz grows as (80/fs)^2: 1.9 % at 400 Hz, 9 % at 300 Hz). Eq. (46): any fs > 0.
double min_sample_rate(Weighting w) noexcept;

// One weighting as a cascade of up to kMaxSections biquads, constructed once.
class WeightingFilter {
public:
    static constexpr std::size_t kMaxSections = 4;
    // Throws std::invalid_argument for a non-finite fs or fs < min_sample_rate(w).
    WeightingFilter(Weighting w, double fs);
    Weighting weighting() const noexcept { return w_; }
    double sample_rate() const noexcept { return fs_; }
    std::size_t sections() const noexcept { return n_; }
    void reset() noexcept;
    // \note Real-time safe.
    double step(double x) noexcept;
    // |H(e^(j 2 pi f / fs))| of the digital cascade, evaluated from its coefficients.
    double digital_gain(double f_hz) const noexcept;

private:
    struct Biquad { double b0, b1, b2, a1, a2, z1, z2; };
    Weighting w_;
    double fs_;
    Iso2631Filter paper_;  // PaperEq46: Eq. (46) exactly as before, bit for bit
    std::array<Biquad, kMaxSections> sos_{};
    std::size_t n_ = 0;
};

}  // namespace suspd::control
