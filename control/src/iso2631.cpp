// Eq. (46), W(s) = (81.89 s^3 + 796.6 s^2 + 1937 s + 0.1446)
//                / (s^4 + 80 s^3 + 2264 s^2 + 7172 s + 21196),
// as two bilinear-transformed second-order sections. The continuous poles and zeros are
// found at construction, paired, and each pair transformed on its own; expanding the whole
// quartic in z would put the near-DC zero (s = -7.5e-5) and the 1.6 rad/s pole pair at the
// mercy of rounding in coefficients of very different size.
#include "suspd/control/iso2631.hpp"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

namespace suspd::control {

namespace {

using cd = std::complex<double>;

constexpr double kNum[4] = {81.89, 796.6, 1937.0, 0.1446};         // s^3 .. s^0
constexpr double kDen[5] = {1.0, 80.0, 2264.0, 7172.0, 21196.0};   // s^4 .. s^0

template <std::size_t M>
cd polyval(const double (&c)[M], cd s) {
    cd y = 0.0;
    for (double ci : c) y = y * s + ci;
    return y;
}

template <std::size_t M>
cd polyder(const double (&c)[M], cd s) {
    cd y = 0.0;
    for (std::size_t i = 0; i + 1 < M; ++i) y = y * s + c[i] * static_cast<double>(M - 1 - i);
    return y;
}

// Roots of a degree-(M-1) polynomial: eigenvalues of its companion matrix, each polished by
// a few Newton steps on the original coefficients.
template <std::size_t M>
std::array<cd, M - 1> roots(const double (&c)[M]) {
    constexpr int n = static_cast<int>(M) - 1;
    Eigen::Matrix<double, n, n> C = Eigen::Matrix<double, n, n>::Zero();
    for (int i = 0; i < n; ++i) C(0, i) = -c[i + 1] / c[0];
    for (int i = 1; i < n; ++i) C(i, i - 1) = 1.0;
    const Eigen::EigenSolver<Eigen::Matrix<double, n, n>> es(C, false);
    std::array<cd, M - 1> r{};
    for (int i = 0; i < n; ++i) {
        cd s = es.eigenvalues()(i);
        for (int it = 0; it < 4; ++it) {
            const cd d = polyder(c, s);
            if (std::abs(d) == 0.0) break;
            s -= polyval(c, s) / d;
        }
        if (std::abs(s.imag()) < 1e-12 * std::max(1.0, std::abs(s))) s = s.real();
        r[static_cast<std::size_t>(i)] = s;
    }
    return r;
}

// s-domain section k (n2 s^2 + n1 s + n0) / (s^2 + d1 s + d0).
struct AnalogSection {
    double n2, n1, n0, d1, d0;
};

// Bilinear transform s = c (1 - z^-1)/(1 + z^-1), c = 2 fs, of one analog section.
template <class Biquad>
void bilinear(const AnalogSection& s, double fs, Biquad& b) noexcept {
    const double c = 2.0 * fs;
    const double c2 = c * c;
    const double a0 = c2 + s.d1 * c + s.d0;
    b.b0 = (s.n2 * c2 + s.n1 * c + s.n0) / a0;
    b.b1 = 2.0 * (s.n0 - s.n2 * c2) / a0;
    b.b2 = (s.n2 * c2 - s.n1 * c + s.n0) / a0;
    b.a1 = 2.0 * (s.d0 - c2) / a0;
    b.a2 = (c2 - s.d1 * c + s.d0) / a0;
    b.z1 = 0.0;
    b.z2 = 0.0;
}

}  // namespace

Iso2631Filter::Iso2631Filter(double fs) {
    if (!std::isfinite(fs) || fs <= 0.0)
        throw std::invalid_argument("Iso2631Filter: fs must be finite and > 0");

    const std::array<cd, 4> p = roots(kDen);
    std::array<cd, 3> z = roots(kNum);

    // Pole pairs: Eq. (46) has two complex-conjugate pairs (-1.58 +- 2.84j, -38.4 +- 23.1j).
    std::array<std::array<cd, 2>, 2> pairs{};
    std::size_t np = 0;
    for (const cd& pi : p) {
        if (pi.imag() > 0.0 && np < 2) pairs[np++] = {pi, std::conj(pi)};
    }
    if (np != 2) throw std::logic_error("Iso2631Filter: Eq. (46) poles are not two complex pairs");
    // Higher-Q pair (closer to the imaginary axis relative to its size) first.
    auto q = [](const std::array<cd, 2>& pp) { return std::abs(pp[0]) / (-2.0 * pp[0].real()); };
    if (q(pairs[1]) > q(pairs[0])) std::swap(pairs[0], pairs[1]);

    // Zeros: each pole pair takes the nearest remaining finite zeros (conjugates together);
    // the zero at infinity (relative degree 1) fills the last slot.
    std::array<bool, 3> used{};
    std::array<AnalogSection, 2> sec{};
    for (std::size_t k = 0; k < 2; ++k) {
        std::array<cd, 2> zz{};
        std::size_t nz = 0;
        while (nz < 2) {
            std::size_t best = 3;
            for (std::size_t j = 0; j < 3; ++j) {
                if (used[j]) continue;
                if (best == 3 || std::abs(z[j] - pairs[k][0]) < std::abs(z[best] - pairs[k][0])) best = j;
            }
            if (best == 3) break;  // no finite zero left: infinity
            used[best] = true;
            zz[nz++] = z[best];
            if (z[best].imag() != 0.0 && nz < 2) {
                for (std::size_t j = 0; j < 3; ++j) {
                    if (!used[j] && std::abs(z[j] - std::conj(z[best])) < 1e-9 * std::abs(z[best])) {
                        used[j] = true;
                        zz[nz++] = z[j];
                        break;
                    }
                }
            }
        }
        AnalogSection& s = sec[k];
        if (nz == 2) {
            s.n2 = 1.0;
            s.n1 = -(zz[0] + zz[1]).real();
            s.n0 = (zz[0] * zz[1]).real();
        } else if (nz == 1) {
            s.n2 = 0.0;
            s.n1 = 1.0;
            s.n0 = -zz[0].real();
        } else {
            s.n2 = 0.0;
            s.n1 = 0.0;
            s.n0 = 1.0;
        }
        s.d1 = -(pairs[k][0] + pairs[k][1]).real();
        s.d0 = (pairs[k][0] * pairs[k][1]).real();
    }
    // The overall gain (leading numerator coefficient; the denominator is monic) goes on the
    // second section, whose numerator is one order lower, so both sections stay near unity.
    sec[1].n2 *= kNum[0];
    sec[1].n1 *= kNum[0];
    sec[1].n0 *= kNum[0];

    for (std::size_t k = 0; k < 2; ++k) bilinear(sec[k], fs, sos_[k]);
}

void Iso2631Filter::reset() noexcept {
    for (Biquad& b : sos_) b.z1 = b.z2 = 0.0;
}

double Iso2631Filter::step(double x) noexcept {
    // Transposed direct form II, section by section.
    for (Biquad& b : sos_) {
        const double y = b.b0 * x + b.z1;
        b.z1 = b.b1 * x - b.a1 * y + b.z2;
        b.z2 = b.b2 * x - b.a2 * y;
        x = y;
    }
    return x;
}

double Iso2631Filter::analog_gain(double f_hz) noexcept {
    const cd s(0.0, 2.0 * std::numbers::pi * f_hz);
    return std::abs(polyval(kNum, s) / polyval(kDen, s));
}

}  // namespace suspd::control
