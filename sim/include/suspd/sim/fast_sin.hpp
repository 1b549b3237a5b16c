// sin(x) and cos(x) without a libm call, for the roads' sums of sinusoids (hundreds of terms
// for an ISO 8608 road) and the plant's exact re-anchoring of a road's phases. Its own code
// also makes the roads independent of the libm version: the same bytes on every glibc.
#pragma once
#include <cmath>

namespace suspd::sim {

namespace detail {
// sin(k pi/2 + r) for |r| <= pi/4 from the quadrant q = k mod 4.
inline double sin_quadrant(double r, int q) noexcept {
    const double r2 = r * r;
    // 1/n! with the alternating signs of the two series.
    constexpr double s3 = -1.0 / 6.0, s5 = 1.0 / 120.0, s7 = -1.0 / 5040.0, s9 = 1.0 / 362880.0,
                     s11 = -1.0 / 39916800.0, s13 = 1.0 / 6227020800.0, s15 = -1.0 / 1307674368000.0,
                     s17 = 1.0 / 355687428096000.0;
    constexpr double c4 = 1.0 / 24.0, c6 = -1.0 / 720.0, c8 = 1.0 / 40320.0, c10 = -1.0 / 3628800.0,
                     c12 = 1.0 / 479001600.0, c14 = -1.0 / 87178291200.0, c16 = 1.0 / 20922789888000.0,
                     c18 = -1.0 / 6402373705728000.0;
    if ((q & 1) == 0) {
        const double s =
            r + r * r2 * (s3 + r2 * (s5 + r2 * (s7 + r2 * (s9 + r2 * (s11 + r2 * (s13 + r2 * (s15 + r2 * s17)))))));
        return q == 0 ? s : -s;
    }
    const double c =
        1.0 + r2 * (-0.5 + r2 * (c4 + r2 * (c6 + r2 * (c8 + r2 * (c10 + r2 * (c12 + r2 * (c14 + r2 * (c16 + r2 * c18))))))));
    return q == 1 ? c : -c;
}

// x = k pi/2 + r, |r| <= pi/4 (Cody-Waite, exact products for |k| < 2^20); false if |x| is
// out of that range (or NaN).
inline bool reduce_half_pi(double x, double& r, int& q) noexcept {
    constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
    constexpr double p1 = 0x1.921fb544p+0;          // pi/2 to 33 bits
    constexpr double p2 = 0x1.0b4611a6p-34;         // the next 33 bits
    constexpr double p3 = 0x1.3198a2e037073p-69;    // the rest, to 53 bits
    constexpr double kRound = 0x1.8p52;             // adding and subtracting it rounds to an integer
    if (!(std::fabs(x) < 0x1.0p20)) return false;
    const double k = (x * kTwoOverPi + kRound) - kRound;
    r = ((x - k * p1) - k * p2) - k * p3;
    q = static_cast<int>(static_cast<long long>(k) & 3);
    return true;
}
}  // namespace detail

// \note Real-time safe. sin(x) within 2.5e-16 of the true value for |x| < 2^20 (so ~1 ulp);
// beyond, or for NaN/inf, std::sin(x).
// x = k pi/2 + r, |r| <= pi/4, with pi/2 split in three parts (Cody-Waite) so that k p1 and
// k p2 are exact for |k| < 2^20; then the Taylor series of sin r or cos r by quadrant, kept
// until the first omitted term is below 1e-19.
inline double fast_sin(double x) noexcept {
    double r;
    int q;
    if (!detail::reduce_half_pi(x, r, q)) return std::sin(x);
    return detail::sin_quadrant(r, q);
}

// \note Real-time safe. cos(x) = sin(x + pi/2): the same reduction one quadrant on, so it is
// as accurate as fast_sin (beyond |x| < 2^20, or for NaN/inf, std::cos(x)).
inline double fast_cos(double x) noexcept {
    double r;
    int q;
    if (!detail::reduce_half_pi(x, r, q)) return std::cos(x);
    return detail::sin_quadrant(r, (q + 1) & 3);
}

}  // namespace suspd::sim
