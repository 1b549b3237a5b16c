// The quarter-car bench as a truth model (MODEL.md §2): Eqs. (1)-(6), (8)-(9), (12), RK4.
#pragma once

#include <array>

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
    double Aas = 0.0047;      // m^2, actuator working area, Eq. (8) (Table 1)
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
    double static_load = 0.0;  // N, (ms(t) + mu) g (the RTF denominator, Eq. A.2)
    double Ft_max = 0.0;       // N, the lift-off bound on Ft: (ms0 + mu) g (see Plant)
    double zr = 0.0;           // m
    double d1 = 0.0;           // m/s
    bool liftoff = false;      // kt (zu - zr) >= Ft_max: the wheel is off the road, Ft clipped, Eq. (5)
};

// Equations (MODEL.md §2), a = x1 - x3, P = kin uv (gauge), ms = ms(t):
//   x1' = x2 + d1(t)                                   Eq. (12)
//   ms x2' = -Fs + Fu [- (ms - ms0) g if mass_weight]  Eq. (1)
//   x3' = x4
//   mu x4' = Fs - Ft - Fu                              Eq. (2)
//   Fs = (ks + ka(a, P)) a + cs (x2 - x4)              Eqs. (3), (6)
//   Ft = min(kt (x3 - zr), (ms0 + mu) g)               Eqs. (4), (5) with lift-off
//   Fu = Aas kin (uv - u0)                             Eqs. (8), (9)
// The lift-off bound is (ms0 + mu) g even with mass_weight: in these coordinates (about the
// equilibrium at ms0) the contact force is (ms0 + mu) g - kt (zu - zr), and a weight change
// moves zu instead (with (ms(t) + mu) g as the bound, a light chassis would "lift off" while
// the tire still carries it).
// Cost: about 85 ns per step (bench/bench_sim.cpp), almost all of it arithmetic: the sines of ms(t),
// d1(t) and of a road made of a base plus a few sinusoids (Road::sines()) advance by rotation
// and the air spring's exp/log by a series, all re-anchored exactly every kAnchorSteps steps;
// the derivative at the start of a step is the one settle() found at the end of the last
// whenever the valve voltage did not change in between.

// Throws std::invalid_argument naming the first parameter that makes the model meaningless.
void validate_plant_params(const PlantParams& p);

class Plant {
public:
    // Throws std::invalid_argument naming a parameter that makes the model meaningless.
    explicit Plant(const PlantParams& p);
    // \note Real-time safe. Starts again at t = 0 from s (outputs() then assume zr = 0 until
    // the first step). A non-finite s is refused: the plant rests at equilibrium instead and
    // nonfinite_state() names the offending member.
    void reset(const PlantState& s) noexcept;
    // \note Real-time safe. Rest at equilibrium, valve at u0, t = 0.
    void reset() noexcept;
    // \note Real-time safe. Advances time by h with the valve command u (V, clamped to
    // [u_min, u_max]) held; one classical RK4 step. `road` must stay alive (and unchanged)
    // between steps: zr(t) at the start of a step is reused from the end of the previous
    // step when the same Road object is passed again. Returns false, and commits nothing (state,
    // time and outputs stay as they were), if a state would become non-finite, or if u_cmd is
    // not finite or h is not a finite positive number; nonfinite_state() then names the cause.
    bool step(double u_cmd, double h, const Road& road) noexcept;
    const PlantState& state() const noexcept { return s_; }
    const PlantOutputs& outputs() const noexcept { return out_; }
    double time() const noexcept { return t_; }
    const PlantParams& params() const noexcept { return p_; }
    // nullptr after a successful step/reset, else what the last call refused:
    // "x1".."x4"/"uv" (a state that would have become non-finite), "u" or "h" (bad input).
    const char* nonfinite_state() const noexcept;

private:
    struct Phase {  // sin and cos of a phase angle
        double s = 0.0, c = 1.0;
    };
    // Time-dependent inputs at one RK4 node (t, t + h/2, t + h).
    struct Node {
        double ms, inv_ms, d1, zr, P, Fu, weight;
        double K0;    // N/m, ks + P dAe/da: the spring rate without the gas term, Eqs. (3), (6)
        double Fnet;  // N, Fu - weight: the sprung mass's forces other than Fs, Eq. (1)
    };
    // The air spring's volume factor f = (V0/V(a))^(gamma+1) at a, and alpha = Ae(a)/V(a),
    // beta = (dAe/da)/(2 V(a)): the RK4 stages of a step get theirs by the series about it
    // (AirSpring::volume_ratio_series of d = V(a')/V(a) - 1 = da (alpha + beta da), da = a' - a,
    // exact as V is quadratic in a, Eq. (6)).
    struct VolumeAnchor {
        double a = 0.0, f = 1.0, alpha = 0.0, beta = 0.0;
        double e[6] = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0};  // AirSpring::volume_ratio_coefficients
    };
    Node make_node(double uv, double zr, Phase m, Phase d) const noexcept;
    void set_rotations(double h) noexcept;
    // Takes the road's sinusoids (Road::sines()) if there are at most kMaxRoadSines, with
    // their phases exactly at t_; else the road is evaluated by zr() at every node.
    void bind_road(const Road& road) noexcept;
    // Moves the volume anchor to the state y (exactly, or by the series from the old one) and
    // sets the outputs there, at node n.
    void settle(const Node& n, const std::array<double, 4>& y, bool exact) noexcept;

    PlantParams p_;
    AirSpring air_;
    PlantState s_{};
    PlantOutputs out_{};
    double t_ = 0.0;
    const char* bad_ = nullptr;
    double w_d1_ = 0.0;      // rad/s, 2 pi d1_freq
    double inv_mu_ = 0.0;    // 1/mu
    double Aas_kin_ = 0.0;   // N/V
    double Ft_max_ = 0.0;    // N, (ms0 + mu) g
    // Phases of ms(t) (mass_omega t) and d1(t) (2 pi d1_freq t) at t_, advanced by rotation
    // and recomputed exactly every kAnchorSteps steps (and when h changes); the volume anchor
    // is recomputed exactly on the same steps.
    static constexpr unsigned kAnchorSteps = 1000;
    Phase pm_{}, pd_{};
    unsigned since_anchor_ = 0;
    double rot_h_ = -1.0;                // the h the rotations below are for
    Phase rm_half_{}, rm_full_{}, rd_half_{}, rd_full_{};
    // zr(t_) of the road passed to the last step, reused as the next step's first node.
    const Road* last_road_ = nullptr;
    double last_zr_ = 0.0;
    VolumeAnchor anchor_{};
    // The road's sinusoids (bound to last_road_): their phases at t_, advanced like pm_/pd_
    // (rotation by h/2 and h, exact every kAnchorSteps steps); road_n_ = 0: zr() instead.
    static constexpr std::size_t kMaxRoadSines = 4;
    std::size_t road_n_ = 0;
    double road_rot_h_ = -1.0;
    std::array<RoadSine, kMaxRoadSines> road_sine_{};
    std::array<Phase, kMaxRoadSines> road_ph_{}, road_half_{}, road_full_{};
    // The end node of the last step and the derivative there (from settle()): the next
    // step's start node and k1 when its valve voltage is the same (end_valid_).
    bool end_valid_ = false;
    double end_uv_ = 0.0;
    std::array<double, 4> end_rates_{};
};

}  // namespace suspd::sim
