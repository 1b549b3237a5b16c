// NDOB of Eq. (19), discretised exactly (control/include/suspd/control/ndob.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "suspd/control/ndob.hpp"

using suspd::control::DesignModel;
using suspd::control::Ndob;

namespace {
const DesignModel kModel{};  // Table 1: f(x1) = -ks x1 / ms0, g = Aas kin / ms0 = 9.4
}

TEST_CASE("control/ndob: constant disturbance, moving state: error decays as e^(-v t)", "[control][ndob]") {
    // Signal consistent with the design model x1' = x2 + d1, x2' = f(x1) + g du + d2:
    //   x2 = X2 (constant), d1 = D1, so x1 = X10 + (X2 + D1) t (a ramp), and du = U held. Then
    //   d2(t) = x2' - f(x1) - g U = (ks/ms0)(X10 + (X2 + D1) t) - g U = c + r t  (a ramp).
    // The continuous observer gives d^' = v (d - d^), d^(0) = 0, so the errors are
    //   e1(t) = D1 e^(-v1 t),   e2(t) = (c - r/v2) e^(-v2 t) + r/v2.
    // With x linear in t and f linear, the first-order hold of w(x) is exact, so the
    // discrete observer hits these values at the samples for ANY v Ts (to rounding).
    const double X10 = 0.01, X2 = 0.05, D1 = 0.015, U = 0.5;
    const double k = kModel.ks / kModel.ms0;
    const double c = k * X10 - kModel.g() * U;
    const double r = k * (X2 + D1);
    const double Ts = 1e-3;

    struct Case { double v; int ticks[3]; };
    // v Ts = 0.02 (checked at 0.1, 0.5, 1 s) and v Ts = 5 (checked after 1, 2, 3 ticks).
    for (const Case cs : {Case{20.0, {100, 500, 1000}}, Case{5000.0, {1, 2, 3}}}) {
        INFO("v Ts = " << cs.v * Ts);
        Ndob ob(kModel, cs.v, cs.v, 0.0, Ts);
        ob.reset(X10, X2);
        int done = 0;
        for (int n = 1; n <= cs.ticks[2]; ++n) {
            const double t = n * Ts;
            REQUIRE(ob.update(X10 + (X2 + D1) * t, X2, U));
            if (n == cs.ticks[done]) {
                const double e1 = D1 - ob.state().d1hat;
                const double e2 = (c + r * t) - ob.state().d2hat;
                CHECK(e1 == Approx(D1 * std::exp(-cs.v * t)).epsilon(1e-7).margin(1e-12));
                CHECK(e2 == Approx((c - r / cs.v) * std::exp(-cs.v * t) + r / cs.v).epsilon(1e-7).margin(1e-10));
                ++done;
            }
        }
        CHECK(done == 3);
    }
}

TEST_CASE("control/ndob: stable for a very large v Ts", "[control][ndob]") {
    // v Ts = 50: e^(-50) = 2e-22, so one tick after a constant d1 appears, d^1 = d1 to rounding.
    Ndob ob(kModel, 50000.0, 50000.0, 0.0, 1e-3);
    ob.reset(0.0, 0.0);
    double x1 = 0.0;
    for (int n = 1; n <= 100; ++n) {
        x1 += 1e-3 * 0.02;  // x2 = 0, d1 = 0.02
        REQUIRE(ob.update(x1, 0.0, 0.0));
        // d2 = -f(x1) here (x2' = 0, du = 0), a ramp r = (ks/ms0) 0.02: lag r / v2.
        CHECK(ob.state().d1hat == Approx(0.02).epsilon(1e-9));
    }
}

TEST_CASE("control/ndob: 0.5 Hz d1 with v = 2 leaves pi/sqrt(pi^2+4) of it unestimated", "[control][ndob]") {
    // d1 = 0.015 sin(pi t). d^1 is d1 through v/(s+v), so d1 - d^1 is d1 through s/(s+v):
    //   rms(d1 - d^1)/rms(d1) = |j pi / (j pi + 2)| = pi / sqrt(pi^2 + 4) = 0.8436,
    //   rms(d^1)/rms(d1)      = 2 / sqrt(pi^2 + 4) = 0.5370.
    // The observer sees the exact model signal: x2 = 0.05 cos(3t) (chosen), and
    //   x1 = int (x2 + d1) = 0.05/3 sin(3t) + (0.015/pi)(1 - cos(pi t)).
    // Measured over t in [10, 20) s: 5 whole periods, the e^(-2t) transient is e^-20 there.
    // MODEL.md allows +-0.03; the exact discretisation does far better, so +-0.005 is used.
    const double Ts = 1e-3, w = std::numbers::pi;
    Ndob ob(kModel, 2.0, 2.0, 0.01, Ts);
    ob.reset(0.0, 0.05);
    double se = 0.0, sd = 0.0, sh = 0.0;
    for (int n = 1; n <= 20000; ++n) {
        const double t = n * Ts;
        const double x2 = 0.05 * std::cos(3 * t);
        const double x1 = 0.05 / 3 * std::sin(3 * t) + 0.015 / w * (1 - std::cos(w * t));
        REQUIRE(ob.update(x1, x2, 0.0));
        if (n > 10000) {
            const double d1 = 0.015 * std::sin(w * t);
            se += (d1 - ob.state().d1hat) * (d1 - ob.state().d1hat);
            sd += d1 * d1;
            sh += ob.state().d1hat * ob.state().d1hat;
        }
    }
    CHECK(std::sqrt(se / sd) == Approx(w / std::sqrt(w * w + 4)).margin(0.005));
    CHECK(std::sqrt(sh / sd) == Approx(2 / std::sqrt(w * w + 4)).margin(0.005));
}

TEST_CASE("control/ndob: d/dt d1hat of a ramp disturbance is its slope", "[control][ndob]") {
    // d1 = R t, x2 = 0, x1 = R t^2 / 2. Continuous: d^1 = R (t - (1 - e^(-v t))/v), so
    // d/dt d^1 = R (1 - e^(-v t)) -> R; the low-passed backward difference of a ramp tends to
    // the same slope. At t = 6 s, v = 2: e^-12 = 6e-6 relative.
    const double Ts = 1e-3, R = 0.01;
    Ndob ob(kModel, 2.0, 2.0, 0.01, Ts);
    ob.reset(0.0, 0.0);
    for (int n = 1; n <= 6000; ++n) {
        const double t = n * Ts;
        REQUIRE(ob.update(R * t * t / 2, 0.0, 0.0));
    }
    CHECK(ob.state().d1hat_dot == Approx(R).epsilon(1e-4));
    CHECK(ob.state().d1hat == Approx(R * (6.0 - 0.5)).epsilon(1e-4));  // lag of R / v
}

TEST_CASE("control/ndob: reset gives d^ = 0, a gain change keeps d^ continuous", "[control][ndob]") {
    Ndob ob(kModel, 2.0, 2.0, 0.01, 1e-3);
    ob.reset(0.01, -0.2);
    // h(0) = -v x(0).
    CHECK(ob.state().h1 == Approx(-2.0 * 0.01));
    CHECK(ob.state().h2 == Approx(-2.0 * -0.2));
    CHECK(ob.state().d1hat == 0.0);
    CHECK(ob.state().d2hat == 0.0);
    // The same sample again right after reset is the reset sample: nothing moves.
    REQUIRE(ob.update(0.01, -0.2, 3.0));
    CHECK(ob.state().d1hat == 0.0);
    CHECK(ob.state().d2hat == 0.0);
    for (int n = 1; n <= 200; ++n) REQUIRE(ob.update(0.01 + 1e-5 * n, -0.2, 0.3));
    const double d1 = ob.state().d1hat, d2 = ob.state().d2hat;
    REQUIRE(d1 != 0.0);
    ob.set_gains(7.0, 9.0, 0.0);
    CHECK(ob.state().d1hat == d1);
    CHECK(ob.state().d2hat == d2);
    CHECK(ob.state().h1 == Approx(d1 - 7.0 * ob.state().x1));
    CHECK(ob.v2() == 9.0);
}

TEST_CASE("control/ndob: a non-finite sample is refused and the state kept", "[control][ndob]") {
    Ndob ob(kModel, 2.0, 2.0, 0.01, 1e-3);
    ob.reset(0.0, 0.0);
    REQUIRE(ob.update(1e-4, 0.01, 0.1));
    const suspd::control::NdobState before = ob.state();
    CHECK_FALSE(ob.update(std::nan(""), 0.01, 0.1));
    CHECK_FALSE(ob.update(2e-4, INFINITY, 0.1));
    CHECK(ob.state().h1 == before.h1);
    CHECK(ob.state().h2 == before.h2);
    CHECK(ob.state().d1hat_dot == before.d1hat_dot);
}
