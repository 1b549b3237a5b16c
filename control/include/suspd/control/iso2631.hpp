// ISO 2631 vertical comfort weighting, Eq. (46), discretised by the bilinear transform.
#pragma once
#include <array>

namespace suspd::control {

class Iso2631Filter {
public:
    explicit Iso2631Filter(double fs);  // fs in Hz
    void reset() noexcept;
    // \note Real-time safe.
    double step(double x) noexcept;
    // |W(j 2 pi f)| of the continuous Eq. (46), for tests and reports.
    static double analog_gain(double f_hz) noexcept;

private:
    // Two second-order sections (transposed direct form II).
    struct Biquad { double b0, b1, b2, a1, a2, z1, z2; };
    std::array<Biquad, 2> sos_{};
};

}  // namespace suspd::control
