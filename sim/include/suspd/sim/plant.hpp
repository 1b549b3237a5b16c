// The quarter-car bench as a truth model (MODEL.md §2): Eqs. (1)-(6), (8)-(9), RK4.
#pragma once

#include "suspd/sim/air_spring.hpp"
#include "suspd/sim/road.hpp"

namespace suspd::sim {

struct PlantParams {
    // Table 1
    double ms0 = 30.0;        // kg
    double mu = 5.5;          // kg
    double ks = 26140.0;      // N/m
    double kt = 190000.0;     // N/m
    double xR = 0.04;         // m, rattle space
    double g = 9.81;          // m/s^2
    AirSpringParams air{};
    // Actuator, Eqs. (8)-(9)
    double kin = 6.0e4;       // Pa/V
    double u0 = 5.0;          // V, bias (static equilibrium)
    double u_min = 0.0, u_max = 10.0;  // V, regulator input range
    double tau_v = 0.0;       // s, first-order regulator lag (0: none)
    double slew_v_per_s = 0.0;  // V/s, regulator slew limit (0: none)
    // Optional damper, Eq. (3) (the paper has none)
    double cs = 0.0;          // N s/m
    // Time-varying sprung mass, Section 4.1: ms(t) = ms0 + mass_amp * sin(mass_omega t)
    double mass_amp = 16.6;   // kg
    double mass_omega = 1.0;  // rad/s
    bool mass_weight = false; // also apply the weight change (ms(t) - ms0) g
    // Mismatched disturbance, Eq. (12): d1(t) = d1_amp sin(2 pi d1_freq t), added to x1'
    double d1_amp = 0.015;    // m/s
    double d1_freq = 0.5;     // Hz
};

// Deviation coordinates (MODEL.md §1): x1 = zs, x2 = zs', x3 = zu, x4 = zu'; uv the
// regulator's output voltage (equals the command when there is no lag/slew).
struct PlantState {
    double x1 = 0.0, x2 = 0.0, x3 = 0.0, x4 = 0.0;
    double uv = 5.0;
};

// Quantities at the end of the last step (the "truth" the metrics use).
struct PlantOutputs {
    double acc = 0.0;          // m/s^2, zs'' from Eq. (1)
    double Fs = 0.0, Fu = 0.0, Ft = 0.0;  // N
    double ka = 0.0;           // N/m, air spring stiffness now, Eq. (6)
    double ms = 30.0;          // kg, ms(t)
    double static_load = 0.0;  // N, (ms(t) + mu) g
    double zr = 0.0;           // m
    double d1 = 0.0;           // m/s
    bool liftoff = false;
};

class Plant {
public:
    explicit Plant(const PlantParams& p);
    // \note Real-time safe. Rest at equilibrium, valve at u0, t = 0.
    void reset(const PlantState& s) noexcept;
    // \note Real-time safe. Advances time by h with the valve command u (V, clamped to
    // [u_min, u_max]) held; one classical RK4 step. Returns false if a state became
    // non-finite (the state is then left non-finite and nonfinite_state() names it).
    bool step(double u_cmd, double h, const Road& road) noexcept;
    const PlantState& state() const noexcept { return s_; }
    const PlantOutputs& outputs() const noexcept { return out_; }
    double time() const noexcept { return t_; }
    const PlantParams& params() const noexcept { return p_; }
    // nullptr when all finite, else "x1".."x4"/"uv".
    const char* nonfinite_state() const noexcept;

private:
    PlantParams p_;
    AirSpring air_;
    PlantState s_{};
    PlantOutputs out_{};
    double t_ = 0.0;
};

}  // namespace suspd::sim
