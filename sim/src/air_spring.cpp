#include "suspd/sim/air_spring.hpp"

#include <cmath>
#include <numbers>

namespace suspd::sim {

AirSpring::AirSpring(const AirSpringParams& p) noexcept
    : p_(p),
      A0_(std::numbers::pi * p.D * p.D / 4.0),
      c_(std::numbers::pi * (28.0 * p.r / 90.0 + std::numbers::pi * p.D / 8.0)),
      // gamma P0 V0^gamma / V0^(gamma+1) = gamma P0 / V0: the constant needs no pow at all.
      k_gas0_(p.gamma * p.P0 / p.V0),
      inv_V0_(1.0 / p.V0),
      gp1_(p.gamma + 1.0) {
    // (1 + d)^-p = sum_k C(-p, k) d^k, C(-p, k) = C(-p, k-1) (-p - k + 1)/k.
    bin_[0] = 1.0;
    for (int k = 1; k < 6; ++k) bin_[k] = bin_[k - 1] * (-gp1_ - (k - 1)) / k;
}

// (V0/V)^(gamma+1) as exp(-(gamma+1) log(V/V0)): cheaper than pow, and V/V0 is near 1.
double AirSpring::volume_factor(double a) const noexcept { return std::exp(-gp1_ * std::log(V(a) * inv_V0_)); }

double AirSpring::gas_stiffness(double a) const noexcept { return gas_stiffness(a, volume_factor(a)); }

// Eq. (6): ka = P dAe/da + gamma P0 V0^gamma Ae^2 / V^(gamma+1).
double AirSpring::ka(double a, double P) const noexcept { return P * c_ + gas_stiffness(a); }

}  // namespace suspd::sim
