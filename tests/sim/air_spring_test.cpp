// Eq. (6) as MODEL.md §2 restates it, against the numbers MODEL.md prints.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "suspd/sim/air_spring.hpp"

using suspd::sim::AirSpring;
using suspd::sim::AirSpringParams;

TEST_CASE("air spring: Table 1 gives MODEL.md's check values", "[sim][air_spring]") {
    const AirSpring air(AirSpringParams{});
    // Ae(0) = pi D^2/4 = pi 0.078^2/4 = pi 0.006084/4 = 4.7784e-3 m^2 (MODEL.md: 4.778e-3).
    CHECK(air.Ae(0.0) == Approx(4.778e-3).margin(0.5e-6));
    // dAe/da = pi (28 r/90 + pi D/8) = pi (0.0065333 + 0.0306305) = pi 0.0371638 = 0.116753 m
    // (MODEL.md: 0.11675).
    CHECK(air.dAe_da() == Approx(0.11675).margin(0.5e-5));
    // ka(0, 0) = gamma P0 V0^gamma Ae(0)^2 / V0^(gamma+1) = gamma P0 Ae(0)^2 / V0
    //          = 1.4 * 101330 * (4.7784e-3)^2 / 7.2e-4 = 141862 * 2.28331e-5 / 7.2e-4 = 4498.8 N/m.
    CHECK(air.ka(0.0, 0.0) == Approx(4.50e3).margin(5.0));
    // ka(0, 3 bar) = 3e5 * 0.116753 + 4498.8 = 35026 + 4499 = 39525 N/m (MODEL.md: 39.5 kN/m).
    CHECK(air.ka(0.0, 3.0e5) == Approx(39.5e3).margin(50.0));
    // Tighter, from the same arithmetic: 4498.8 and 39524.7 to 0.1 %.
    CHECK(air.ka(0.0, 0.0) == Approx(4498.8).epsilon(1e-3));
    CHECK(air.ka(0.0, 3.0e5) == Approx(39524.7).epsilon(1e-3));
}

TEST_CASE("air spring: V is V0 plus the integral of Ae, ka follows the printed formula", "[sim][air_spring]") {
    const AirSpringParams p{};
    const AirSpring air(p);
    const double A0 = std::numbers::pi * p.D * p.D / 4.0;
    const double c = std::numbers::pi * (28.0 * p.r / 90.0 + std::numbers::pi * p.D / 8.0);
    for (double a : {-0.03, -0.01, 0.0, 0.005, 0.02, 0.04}) {
        // V(a) = V0 + A0 a + c a^2/2; its derivative is Ae(a) (checked by a central difference).
        CHECK(air.V(a) == Approx(p.V0 + A0 * a + c * a * a / 2.0).epsilon(1e-14));
        const double dV = (air.V(a + 1e-6) - air.V(a - 1e-6)) / 2e-6;
        CHECK(dV == Approx(air.Ae(a)).epsilon(1e-8));
        // Eq. (6) written with pow, as MODEL.md prints it.
        const double P = 2.0e5;
        const double ka = P * c + p.gamma * p.P0 * std::pow(p.V0, p.gamma) * air.Ae(a) * air.Ae(a) /
                                      std::pow(air.V(a), p.gamma + 1.0);
        CHECK(air.ka(a, P) == Approx(ka).epsilon(1e-13));
    }
}

TEST_CASE("air spring: the series about a nearby deflection is exact to rounding", "[sim][air_spring]") {
    const AirSpring air(AirSpringParams{});
    // |dV/V| < 1e-3 takes the series: its first omitted term, C(-2.4, 6) d^6 = 12.75 d^6, is
    // below 1.3e-17 relative, so the series agrees with exp/log to a few ulp.
    for (double a_ref : {-0.03, 0.0, 0.015}) {
        const double f_ref = air.volume_factor(a_ref);
        const double inv_V = 1.0 / air.V(a_ref);
        for (double da : {-6e-3, -1e-4, -1e-6, 1e-7, 3e-5, 6e-3}) {
            const double a = a_ref + da;
            CHECK(air.volume_factor_near(a, inv_V, f_ref) == Approx(air.volume_factor(a)).epsilon(1e-15));
        }
    }
    // (V0/V(a))^(gamma+1) with pow, for one value.
    const double a = 0.01;
    CHECK(air.volume_factor(a) == Approx(std::pow(7.2e-4 / air.V(a), 2.4)).epsilon(1e-14));
}
