// Switching functions and the adaptive switching gain (control/include/suspd/control/switching.hpp).
#include <catch2/catch.hpp>

#include <cmath>

#include "suspd/control/switching.hpp"

using namespace suspd::control;

TEST_CASE("control/switching: sign and sat(S/phi)", "[control][switching]") {
    CHECK(sign_switch(0.3) == 1.0);
    CHECK(sign_switch(-1e-12) == -1.0);
    CHECK(sign_switch(0.0) == 0.0);
    // sat(S/phi): linear inside the layer, +-1 outside.
    CHECK(sat_switch(0.05, 0.1) == Approx(0.5));
    CHECK(sat_switch(-0.02, 0.1) == Approx(-0.2));
    CHECK(sat_switch(0.1, 0.1) == 1.0);
    CHECK(sat_switch(7.0, 0.1) == 1.0);
    CHECK(sat_switch(-7.0, 0.1) == -1.0);
    CHECK(std::isnan(sat_switch(std::nan(""), 0.1)));  // NaN is not hidden
    CHECK(switch_value(SwitchingKind::Sign, 0.05, 0.1) == 1.0);
    CHECK(switch_value(SwitchingKind::Sat, 0.05, 0.1) == Approx(0.5));
}

TEST_CASE("control/switching: adaptive gain follows the exact solution of its ODE", "[control][switching]") {
    // eta' = kappa |S| - l (eta - eta_min) with |S| held is linear; its exact solution after
    // n ticks from eta0 is
    //   eta_n = eta_min + e^(-l n Ts)(eta0 - eta_min) + (kappa |S| / l)(1 - e^(-l n Ts)),
    // and the per-tick update composes to it exactly (while inside the bounds).
    AdaptiveGain a;
    a.enabled = true;
    a.kappa = 50.0;
    a.leakage = 0.5;
    a.eta_min = 5.0;
    a.eta_max = 60.0;
    const double Ts = 1e-3, S = 0.1, eta0 = 20.0;
    AdaptiveGainIntegrator ad;
    ad.configure(a, Ts);
    double eta = ad.initial(eta0);
    CHECK(eta == 20.0);
    for (int n = 1; n <= 2000; ++n) eta = ad.step(eta, S);
    const double t = 2.0;
    const double expect = a.eta_min + std::exp(-a.leakage * t) * (eta0 - a.eta_min) +
                          a.kappa * S / a.leakage * (1 - std::exp(-a.leakage * t));
    CHECK(eta == Approx(expect).epsilon(1e-10));  // 5 + 15 e^-1 + 10 (1 - e^-1) = 16.84

    SECTION("no leakage: a ramp kappa |S| t") {
        a.leakage = 0.0;
        ad.configure(a, Ts);
        double e = 20.0;
        for (int n = 1; n <= 1000; ++n) e = ad.step(e, -0.2);
        CHECK(e == Approx(20.0 + 50.0 * 0.2 * 1.0).epsilon(1e-12));
    }
    SECTION("clamped to [eta_min, eta_max]") {
        double e = 20.0;
        for (int n = 1; n <= 100000; ++n) e = ad.step(e, 10.0);  // would go to 5 + 1000
        CHECK(e == 60.0);
        for (int n = 1; n <= 100000; ++n) e = ad.step(e, 0.0);  // leaks towards eta_min
        CHECK(e == Approx(5.0).margin(1e-9));
        CHECK(ad.initial(100.0) == 60.0);
        CHECK(ad.initial(1.0) == 5.0);
    }
}
