// The generic RK4 step against closed forms.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <numbers>

#include "suspd/sim/rk4.hpp"

using suspd::sim::Rk4Node;
using suspd::sim::rk4_step;
using suspd::sim::Rk4State;

namespace {

// x'' = -w^2 x from x = 1, x' = 0 until T with n steps; returns x(T).
double oscillator(double w, double T, int n) {
    auto f = [w](Rk4Node, double, const Rk4State<2>& y) noexcept { return Rk4State<2>{y[1], -w * w * y[0]}; };
    Rk4State<2> y{1.0, 0.0};
    const double h = T / n;
    for (int i = 0; i < n; ++i) y = rk4_step<2>(f, i * h, y, h);
    return y[0];
}

}  // namespace

TEST_CASE("rk4: undamped oscillator, error of order h^4", "[sim][rk4]") {
    const double w = 2.0 * std::numbers::pi;  // 1 Hz
    // T = 2.25 s: x = cos(4.5 pi) = 0 where the slope is largest, so the phase error (order h^4)
    // dominates; at a peak the amplitude error (order h^5) would.
    const double T = 2.25;
    const double e1 = std::fabs(oscillator(w, T, 100) - std::cos(w * T));
    const double e2 = std::fabs(oscillator(w, T, 200) - std::cos(w * T));
    const double e3 = std::fabs(oscillator(w, T, 400) - std::cos(w * T));
    // Global error C h^4: halving h divides it by 2^4 = 16.
    CHECK(e1 / e2 == Approx(16.0).epsilon(0.05));
    CHECK(e2 / e3 == Approx(16.0).epsilon(0.05));
    // For y' = i w y, RK4 multiplies by R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24 (z = i w h) per step:
    // x(T) = Re R^n exactly. |R(z)| = 1 - z^6/144..., arg R = wh - (wh)^5/120..., so the error is
    // about n (wh)^5/120 sin(wT) + amplitude terms; the closed form is the exact reference.
    for (int n : {100, 200, 400}) {
        const std::complex<double> z(0.0, w * T / n);
        const std::complex<double> R = 1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0;
        CHECK(oscillator(w, T, n) == Approx(std::pow(R, n).real()).margin(1e-12));
    }
}

TEST_CASE("rk4: nodes and times of the four stages", "[sim][rk4]") {
    // y' = t^3 is integrated exactly by RK4 (Simpson's rule is exact for cubics):
    // y(1) = 1/4 with one step of h = 1; and the stages see Start, Mid, Mid, End.
    int counts[3] = {0, 0, 0};
    auto f = [&counts](Rk4Node node, double t, const Rk4State<1>&) noexcept {
        ++counts[static_cast<int>(node)];
        return Rk4State<1>{t * t * t};
    };
    const Rk4State<1> y = rk4_step<1>(f, 0.0, Rk4State<1>{0.0}, 1.0);
    CHECK(y[0] == Approx(0.25).epsilon(1e-15));
    CHECK(counts[0] == 1);
    CHECK(counts[1] == 2);
    CHECK(counts[2] == 1);
}
