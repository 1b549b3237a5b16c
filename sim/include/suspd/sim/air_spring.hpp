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
// \note Every method is real-time safe (no allocation, no exception). The small ones are
// inline: the plant calls them at every RK4 stage.
class AirSpring {
public:
    explicit AirSpring(const AirSpringParams& p) noexcept;
    // Eq. (6): the effective area is linear in the deflection.
    double Ae(double a) const noexcept { return A0_ + c_ * a; }  // m^2, at deflection a = zs - zu
    double dAe_da() const noexcept { return c_; }                // m
    // Eq. (6): V(a) = V0 + the integral of Ae from 0 to a.
    double V(double a) const noexcept { return p_.V0 + a * (A0_ + 0.5 * c_ * a); }  // m^3
    double ka(double a, double P) const noexcept;  // N/m at gauge pressure P (Pa)

    // The pressure-independent (gas compression) part of ka:
    // gamma P0 V0^gamma Ae(a)^2 / V(a)^(gamma+1), so ka(a, P) = P dAe/da + gas_stiffness(a).
    double gas_stiffness(double a) const noexcept;
    // The same from the volume factor vf = (V0/V(a))^(gamma+1), its only transcendental part:
    // gamma P0 V0^gamma Ae^2 / V^(gamma+1) = (gamma P0/V0) Ae^2 vf.
    double gas_stiffness(double a, double vf) const noexcept {
        const double A = Ae(a);
        return k_gas0_ * A * A * vf;
    }
    // gas_stiffness(a, vf) / vf = (gamma P0/V0) Ae(a)^2: the part known before vf is.
    double gas_stiffness_per_vf(double a) const noexcept {
        const double A = Ae(a);
        return k_gas0_ * A * A;
    }
    double volume_factor(double a) const noexcept;
    // volume_factor(a) from f_ref = volume_factor(a_ref) and inv_V_ref = 1/V(a_ref) at a nearby
    // a_ref, without exp/log: (V_ref/V)^(gamma+1) = (1 + d)^-(gamma+1), d = V/V_ref - 1, by its
    // binomial series to d^5 while |d| < 1e-3 (for gamma <= 1.7 the remainder is below 2e-17
    // relative: exact to rounding), else evaluated directly. The plant's RK4 stages lie this close to their start.
    double volume_factor_near(double a, double inv_V_ref, double f_ref) const noexcept {
        const double d = V(a) * inv_V_ref - 1.0;
        if (!series_applies(d)) return volume_factor(a);
        return f_ref * volume_ratio_series(d);
    }
    // Where volume_ratio_series() is exact to rounding.
    static bool series_applies(double d) noexcept { return d < 1.0e-3 && d > -1.0e-3; }
    // (1 + d)^-(gamma+1) by the binomial series to d^5, for series_applies(d); 1 at d = 0.
    double volume_ratio_series(double d) const noexcept {
        // Estrin's scheme: a shorter dependency chain than Horner (this sits on the RK4 stages'
        // critical path).
        const double d2 = d * d;
        const double lo = 1.0 + d * bin_[1];
        const double mid = bin_[2] + d * bin_[3];
        const double hi = bin_[4] + d * bin_[5];
        return lo + d2 * (mid + d2 * hi);
    }
    // The same series as a polynomial in da, for d = da (alpha + beta da) (V(a_ref + da)/V(a_ref)
    // - 1, with alpha = Ae(a_ref)/V(a_ref), beta = (dAe/da)/(2 V(a_ref))): e[k] = the da^k
    // coefficient of sum_j bin_j d^j to da^5 (the dropped terms are O(d^6), as above). Used
    // while series_applies(d): d need not be on the critical path then.
    void volume_ratio_coefficients(double alpha, double beta, double (&e)[6]) const noexcept {
        const double a2 = alpha * alpha, a3 = a2 * alpha;
        e[0] = 1.0;
        e[1] = bin_[1] * alpha;
        e[2] = bin_[1] * beta + bin_[2] * a2;
        e[3] = 2.0 * bin_[2] * alpha * beta + bin_[3] * a3;
        e[4] = bin_[2] * beta * beta + 3.0 * bin_[3] * a2 * beta + bin_[4] * a2 * a2;
        e[5] = 3.0 * bin_[3] * alpha * beta * beta + 4.0 * bin_[4] * a3 * beta + bin_[5] * a3 * a2;
    }
    static double volume_ratio_poly(const double (&e)[6], double da) noexcept {
        const double x2 = da * da;  // Estrin's scheme, as volume_ratio_series
        return (e[0] + da * e[1]) + x2 * ((e[2] + da * e[3]) + x2 * (e[4] + da * e[5]));
    }
    const AirSpringParams& params() const noexcept { return p_; }

private:
    AirSpringParams p_;
    double A0_, c_;  // Ae(a) = A0_ + c_ a
    double k_gas0_;  // gamma P0 / V0 = gamma P0 V0^gamma / V0^(gamma+1), N/m^5
    double inv_V0_;  // 1/V0
    double gp1_;     // gamma + 1
    double bin_[6];  // binomial coefficients C(-(gamma+1), k) of (1 + d)^-(gamma+1), bin_[0] = 1
};

}  // namespace suspd::sim
