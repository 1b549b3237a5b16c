#include "suspd/sim/air_spring.hpp"

#include <cmath>
#include <numbers>

namespace suspd::sim {

AirSpring::AirSpring(const AirSpringParams& p) noexcept
    : p_(p),
      A0_(std::numbers::pi * p.D * p.D / 4.0),
      c_(std::numbers::pi * (28.0 * p.r / 90.0 + std::numbers::pi * p.D / 8.0)),
      // V0^gamma / V0^(gamma+1) = 1/V0: the constant needs no pow at all.
      k_gas0_(p.gamma * p.P0 / p.V0),
      inv_V0_(1.0 / p.V0),
      gp1_(p.gamma + 1.0) {}

// Eq. (6): effective area, linear in the deflection.
double AirSpring::Ae(double a) const noexcept { return A0_ + c_ * a; }

double AirSpring::dAe_da() const noexcept { return c_; }

// Eq. (6): V(a) = V0 + integral of Ae from 0 to a.
double AirSpring::V(double a) const noexcept { return p_.V0 + a * (A0_ + 0.5 * c_ * a); }

// Eq. (6), second term, written as (gamma P0/V0) Ae^2 (V0/V)^(gamma+1): one exp and one
// log of a number near 1 instead of two pows (the plant evaluates this 4 times per step).
double AirSpring::gas_stiffness(double a) const noexcept {
    const double A = Ae(a);
    const double q = V(a) * inv_V0_;
    return k_gas0_ * A * A * std::exp(-gp1_ * std::log(q));
}

// Eq. (6): ka = P dAe/da + gamma P0 V0^gamma Ae^2 / V^(gamma+1).
double AirSpring::ka(double a, double P) const noexcept { return P * c_ + gas_stiffness(a); }

}  // namespace suspd::sim
