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

class AirSpring {
public:
    explicit AirSpring(const AirSpringParams& p) noexcept;
    double Ae(double a) const noexcept;       // m^2, effective area at deflection a = zs - zu
    double dAe_da() const noexcept;           // m
    double V(double a) const noexcept;        // m^3
    double ka(double a, double P) const noexcept;  // N/m at gauge pressure P (Pa)
    const AirSpringParams& params() const noexcept { return p_; }

private:
    AirSpringParams p_;
    double A0_, c_;  // Ae(a) = A0_ + c_ a
};

}  // namespace suspd::sim
