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
#include <string>
#include <string_view>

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

// Bilinear transform s = c (1 - z^-1)/(1 + z^-1) of one analog section; c = 2 fs is the
// plain transform, c = w_p / tan(w_p / (2 fs)) pre-warps it to be exact at w_p.
template <class Biquad>
void bilinear_c(const AnalogSection& s, double c, Biquad& b) noexcept {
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

// Eq. (46)'s sections: the plain transform, c = 2 fs.
template <class Biquad>
void bilinear(const AnalogSection& s, double fs, Biquad& b) noexcept {
    bilinear_c(s, 2.0 * fs, b);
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

// ---------------------------------------------------------------------------------------
// ISO 2631-1:1997 Annex A: the exact weightings.
//
// H(p) = Hh(p) Hl(p) Ht(p) Hs(p), Eq. (A.5), each factor one second-order section:
//   Hh = 1 / (1 + sqrt2 w1/p + (w1/p)^2)                       high-pass, Eq. (A.1)
//   Hl = 1 / (1 + sqrt2 p/w2 + (p/w2)^2)                        low-pass, Eq. (A.2)
//   Ht = (1 + p/w3) / (1 + p/(Q4 w4) + (p/w4)^2)                a-v transition, Eq. (A.3)
//   Hs = (1 + p/(Q5 w5) + (p/w5)^2) / (1 + p/(Q6 w6) + (p/w6)^2) (w5/w6)^2   upward step, Eq. (A.4)
// with p = j 2 pi f, w_i = 2 pi f_i, and f_i, Q_i of Table A.1.
namespace suspd::control {

namespace {

struct AnnexA {
    double f1, f2;      // Hz, band limits (Butterworth, Q = 1/sqrt2)
    double f3, f4, Q4;  // Hz, Hz, -: acceleration-velocity transition
    double f5, Q5;      // upward step; f5 = 0: none (Wd)
    double f6, Q6;
    // Pre-warp frequencies (Hz) of the low-pass and the transition: our design choice, not
    // the standard's. The bilinear maps digital f to analog f (1 + (pi/fs)^2 (f^2 - fp^2)/3
    // + ...), so a section pre-warped at fp is exact there and its error elsewhere is its
    // log-slope times that factor. Only Hl and Ht have a slope in the upper band (Hh and Hs
    // are flat above ~10 Hz, where warping acts), and the minimax fp of the summed error over
    // 0.5-80 Hz does not depend on fs to first order. Pre-warped at their own corners
    // (100 Hz, f4) the filter is 1.4 % low at 80 Hz at fs = 1 kHz and 5.7 % at 500 Hz;
    // at these values the worst error over 0.5-80 Hz is 0.11 % (Wk) / 0.19 % (Wd) at 1 kHz
    // and 0.8 % / 0.75 % at 500 Hz (chosen by minimax over 0.5-80 Hz at 500 Hz and 1 kHz).
    double fp_low, fp_transition;
};

// Table A.1 of ISO 2631-1:1997.
constexpr AnnexA kWk{0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 130.0, 25.0};
constexpr AnnexA kWd{0.4, 100.0, 2.0, 2.0, 0.63, 0.0, 0.0, 0.0, 0.0, 132.0, 24.0};

constexpr double kTwoPi = 2.0 * std::numbers::pi;

const AnnexA& annex_a(Weighting w) noexcept { return w == Weighting::Iso2631Wd ? kWd : kWk; }

struct PrewarpedSection {
    AnalogSection s;
    double fp;  // Hz: where the digital section equals the analog one exactly
};

// The sections of Eq. (A.5) in s = p, monic denominators: (n2 s^2 + n1 s + n0)/(s^2 + d1 s + d0).
std::size_t annex_a_sections(const AnnexA& a, std::array<PrewarpedSection, 4>& out) noexcept {
    const double w1 = kTwoPi * a.f1, w2 = kTwoPi * a.f2, w3 = kTwoPi * a.f3, w4 = kTwoPi * a.f4;
    const double r2 = std::numbers::sqrt2;
    std::size_t n = 0;
    // Eq. (A.1): Hh = s^2 / (s^2 + sqrt2 w1 s + w1^2); pre-warped at its corner f1.
    out[n++] = {{1.0, 0.0, 0.0, r2 * w1, w1 * w1}, a.f1};
    // Eq. (A.2): Hl = w2^2 / (s^2 + sqrt2 w2 s + w2^2).
    out[n++] = {{0.0, 0.0, w2 * w2, r2 * w2, w2 * w2}, a.fp_low};
    // Eq. (A.3): Ht = (w4^2 / w3) (s + w3) / (s^2 + (w4/Q4) s + w4^2).
    out[n++] = {{0.0, w4 * w4 / w3, w4 * w4, w4 / a.Q4, w4 * w4}, a.fp_transition};
    if (a.f5 > 0.0) {
        // Eq. (A.4): the (w5/w6)^2 factor makes both quadratics monic:
        // Hs = (s^2 + (w5/Q5) s + w5^2) / (s^2 + (w6/Q6) s + w6^2); pre-warped between its
        // corners (it is flat well below the frequencies where warping matters).
        const double w5 = kTwoPi * a.f5, w6 = kTwoPi * a.f6;
        out[n++] = {{1.0, w5 / a.Q5, w5 * w5, w6 / a.Q6, w6 * w6}, std::sqrt(a.f5 * a.f6)};
    }
    return n;
}

cd section_response(const AnalogSection& s, cd p) noexcept {
    return (s.n2 * p * p + s.n1 * p + s.n0) / (p * p + s.d1 * p + s.d0);
}

}  // namespace

const char* to_string(Weighting w) noexcept {
    switch (w) {
        case Weighting::PaperEq46: return kWeightingNames[0];
        case Weighting::Iso2631Wk: return kWeightingNames[1];
        case Weighting::Iso2631Wd: return kWeightingNames[2];
    }
    return "?";
}

bool parse_weighting(const char* s, Weighting& out) noexcept {
    if (s == nullptr) return false;
    const std::string_view v(s);
    for (Weighting w : {Weighting::PaperEq46, Weighting::Iso2631Wk, Weighting::Iso2631Wd}) {
        if (v == to_string(w)) {
            out = w;
            return true;
        }
    }
    return false;
}

double analog_gain(Weighting w, double f_hz) noexcept {
    if (w == Weighting::PaperEq46) return Iso2631Filter::analog_gain(f_hz);
    std::array<PrewarpedSection, 4> sec{};
    const std::size_t n = annex_a_sections(annex_a(w), sec);
    const cd p(0.0, kTwoPi * f_hz);
    cd h = 1.0;
    for (std::size_t k = 0; k < n; ++k) h *= section_response(sec[k].s, p);  // Eq. (A.5)
    return std::abs(h);
}

double min_sample_rate(Weighting w) noexcept { return w == Weighting::PaperEq46 ? 0.0 : 500.0; }

WeightingFilter::WeightingFilter(Weighting w, double fs) : w_(w), fs_(fs), paper_(fs) {
    // paper_ has already refused a non-finite or non-positive fs.
    if (fs < min_sample_rate(w))
        throw std::invalid_argument(std::string("WeightingFilter: ") + to_string(w) + " needs fs >= " +
                                    std::to_string(static_cast<int>(min_sample_rate(w))) + " Hz, got " +
                                    std::to_string(fs) +
                                    " Hz (the 100 Hz band limit and the 0.5-80 Hz band within 1 %)");
    if (w == Weighting::PaperEq46) return;
    std::array<PrewarpedSection, 4> sec{};
    n_ = annex_a_sections(annex_a(w), sec);
    for (std::size_t k = 0; k < n_; ++k) {
        const double wp = kTwoPi * sec[k].fp;
        bilinear_c(sec[k].s, wp / std::tan(wp / (2.0 * fs)), sos_[k]);
    }
}

void WeightingFilter::reset() noexcept {
    paper_.reset();
    for (Biquad& b : sos_) b.z1 = b.z2 = 0.0;
}

double WeightingFilter::step(double x) noexcept {
    if (w_ == Weighting::PaperEq46) return paper_.step(x);  // Eq. (46)
    // Eq. (A.5), section by section, transposed direct form II.
    for (std::size_t k = 0; k < n_; ++k) {
        Biquad& b = sos_[k];
        const double y = b.b0 * x + b.z1;
        b.z1 = b.b1 * x - b.a1 * y + b.z2;
        b.z2 = b.b2 * x - b.a2 * y;
        x = y;
    }
    return x;
}

double WeightingFilter::digital_gain(double f_hz) const noexcept {
    const cd z1 = std::exp(cd(0.0, -kTwoPi * f_hz / fs_));  // z^-1
    cd h = 1.0;
    auto apply = [&](double b0, double b1, double b2, double a1, double a2) {
        h *= (b0 + b1 * z1 + b2 * z1 * z1) / (1.0 + a1 * z1 + a2 * z1 * z1);
    };
    if (w_ == Weighting::PaperEq46) {
        for (const auto& b : paper_.sos_) apply(b.b0, b.b1, b.b2, b.a1, b.a2);
    } else {
        for (std::size_t k = 0; k < n_; ++k) apply(sos_[k].b0, sos_[k].b1, sos_[k].b2, sos_[k].a1, sos_[k].a2);
    }
    return std::abs(h);
}

}  // namespace suspd::control
