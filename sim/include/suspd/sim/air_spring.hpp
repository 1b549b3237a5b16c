// FESTO EB-145-100 air spring, Eq. (6) as MODEL.md §2 restates it.
#pragma once

namespace suspd::sim {

struct AirSpringParams {
    double D = 0.078;      // m, bellows diameter (Table 1)
    double r = 0.021;      // m (Table 1)
    double V0 = 7.2e-4;    // m^3 (Table 1)
    double P0 = 101330.0;  // Pa (Table 1)
    double gamma = 1.4;    // (Table 1)
};

// With a = zs - zu (MODEL.md §2):
//   Ae(a) = pi D^2/4 + pi (28 r/90 + pi D/8) a
//   V(a)  = V0 + (pi D^2/4) a + pi (28 r/90 + pi D/8) a^2/2
//   ka(a, P) = P dAe/da + gamma P0 V0^gamma Ae(a)^2 / V(a)^(gamma+1)
// The model is meaningless once Ae nears zero (a ~ -0.041 m with Table 1).
// \note Every method is real-time safe (no allocation, no exception).
class AirSpring {
public:
    explicit AirSpring(const AirSpringParams& p) noexcept;
    double Ae(double a) const noexcept;       // m^2, effective area at deflection a = zs - zu
    double dAe_da() const noexcept;           // m
    double V(double a) const noexcept;        // m^3
    double ka(double a, double P) const noexcept;  // N/m at gauge pressure P (Pa)
    // The pressure-independent (gas compression) part of ka:
    // gamma P0 V0^gamma Ae(a)^2 / V(a)^(gamma+1), so ka(a, P) = P dAe/da + gas_stiffness(a).
    double gas_stiffness(double a) const noexcept;
    const AirSpringParams& params() const noexcept { return p_; }

private:
    AirSpringParams p_;
    double A0_, c_;  // Ae(a) = A0_ + c_ a
    double k_gas0_;  // gamma P0 / V0 = gamma P0 V0^gamma / V0^(gamma+1), N/m^5
    double inv_V0_;  // 1/V0
    double gp1_;     // gamma + 1
};

}  // namespace suspd::sim
