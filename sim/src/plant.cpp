#include "suspd/sim/plant.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "suspd/sim/fast_sin.hpp"
#include "suspd/sim/regulator.hpp"
#include "suspd/sim/rk4.hpp"

namespace suspd::sim {
namespace {

// sin, cos of x + y from those of x and y.
template <class P>
P rotate(P x, P y) noexcept {
    return P{x.s * y.c + x.c * y.s, x.c * y.c - x.s * y.s};
}

template <class P>
P exact_phase(double w, double t) noexcept {
    return P{std::sin(w * t), std::cos(w * t)};
}

}  // namespace

Plant::Plant(const PlantParams& p) : p_(p), air_(p.air) {
    validate_plant_params(p_);
    w_d1_ = 2.0 * std::numbers::pi * p_.d1_freq;
    inv_mu_ = 1.0 / p_.mu;
    Aas_kin_ = p_.Aas * p_.kin;
    // Deviation coordinates about the equilibrium at ms0: the contact force is
    // (ms0 + mu) g - kt (zu - zr) >= 0 whatever the mass does later (a weight change shows up
    // in zu, not here), so the tire pulls at most (ms0 + mu) g (MODEL.md §2).
    Ft_max_ = (p_.ms0 + p_.mu) * p_.g;
    reset();
}

void Plant::reset() noexcept {
    PlantState rest{};
    rest.uv = p_.u0;
    reset(rest);
}

void Plant::reset(const PlantState& s) noexcept {
    bad_ = nullptr;
    if (!std::isfinite(s.x1)) bad_ = "x1";
    else if (!std::isfinite(s.x2)) bad_ = "x2";
    else if (!std::isfinite(s.x3)) bad_ = "x3";
    else if (!std::isfinite(s.x4)) bad_ = "x4";
    else if (!std::isfinite(s.uv)) bad_ = "uv";
    if (bad_ == nullptr) {
        s_ = s;
    } else {
        s_ = PlantState{};
        s_.uv = p_.u0;
    }
    t_ = 0.0;
    pm_ = Phase{};  // sin 0, cos 0
    pd_ = Phase{};
    since_anchor_ = 0;
    rot_h_ = -1.0;
    last_road_ = nullptr;
    last_zr_ = 0.0;
    road_n_ = 0;
    road_rot_h_ = -1.0;
    end_valid_ = false;  // the rest state's derivative assumed zr = 0: not a step's start
    settle(make_node(s_.uv, 0.0, pm_, pd_), {s_.x1, s_.x2, s_.x3, s_.x4}, true);
}

Plant::Node Plant::make_node(double uv, double zr, Phase m, Phase d) const noexcept {
    Node n{};
    // Section 4.1: ms(t) = ms0 + mass_amp sin(mass_omega t); Eq. (12): d1 = d1_amp sin(2 pi f t).
    n.ms = p_.ms0 + p_.mass_amp * m.s;
    n.inv_ms = 1.0 / n.ms;
    n.d1 = p_.d1_amp * d.s;
    n.zr = zr;
    n.P = p_.kin * uv;                 // Eq. (9): P = kin u (gauge)
    n.Fu = Aas_kin_ * (uv - p_.u0);    // Eqs. (8)-(9) about the bias: Fu = Aas kin (u - u0)
    // The mass change as inertia only (the paper), or also as weight.
    n.weight = p_.mass_weight ? (n.ms - p_.ms0) * p_.g : 0.0;
    n.K0 = p_.ks + n.P * air_.dAe_da();
    n.Fnet = n.Fu - n.weight;
    return n;
}

void Plant::set_rotations(double h) noexcept {
    rot_h_ = h;
    rm_half_ = exact_phase<Phase>(p_.mass_omega, 0.5 * h);
    rm_full_ = exact_phase<Phase>(p_.mass_omega, h);
    rd_half_ = exact_phase<Phase>(w_d1_, 0.5 * h);
    rd_full_ = exact_phase<Phase>(w_d1_, h);
}

namespace {
// Eqs. (3), (6): Fs = (ks + P dAe/da + G vf) a + cs (x2 - x4), G = gas_stiffness_per_vf(a),
// with vf = f r (r = 1 when vf is known outright): grouped so that r, the input on the
// critical path of an RK4 stage, comes in last. The stages and settle() share it, so that
// settle()'s derivative is a stage's to the bit.
__attribute__((always_inline)) inline double spring_force(double K0, double a, double cs, double dv, double Gaf,
                                                          double r) noexcept {
    return (K0 * a + cs * dv) + Gaf * r;
}

// sin, cos of w t + phase, evaluated (the re-anchoring of a road's sine).
template <class P>
P road_phase(const RoadSine& r, double t) noexcept {
    const double x = r.omega * t + r.phase;
    return P{fast_sin(x), fast_cos(x)};
}
}  // namespace

void Plant::bind_road(const Road& road) noexcept {
    const std::size_t n = road.sines(road_sine_.data(), kMaxRoadSines);
    road_n_ = n <= kMaxRoadSines ? n : 0;
    road_rot_h_ = -1.0;
    for (std::size_t i = 0; i < road_n_; ++i) road_ph_[i] = road_phase<Phase>(road_sine_[i], t_);
}

// Inlined into step() (its one hot caller): the call and the reloads of everything it reads
// were ~15 % of its cost.
__attribute__((always_inline)) inline void Plant::settle(const Node& n, const std::array<double, 4>& y,
                                                         bool exact) noexcept {
    const double a = y[0] - y[2];
    // The new anchor by the series about the old one (exact to rounding) but every
    // kAnchorSteps steps exactly, so rounding cannot accumulate: exp and log are the
    // dominant cost of a step otherwise.
    const double da = a - anchor_.a;
    const double d = da * (anchor_.alpha + anchor_.beta * da);  // V(a)/V(a_anchor) - 1
    anchor_.f = exact || !AirSpring::series_applies(d) ? air_.volume_factor(a)
                                                       : anchor_.f * AirSpring::volume_ratio_poly(anchor_.e, da);
    anchor_.a = a;
    const double inv_V = 1.0 / air_.V(a);
    anchor_.alpha = air_.Ae(a) * inv_V;
    anchor_.beta = 0.5 * air_.dAe_da() * inv_V;
    air_.volume_ratio_coefficients(anchor_.alpha, anchor_.beta, anchor_.e);
    const double ka = n.P * air_.dAe_da() + air_.gas_stiffness(a, anchor_.f);  // Eq. (6)
    const double Fs = spring_force(n.K0, a, p_.cs, y[1] - y[3], air_.gas_stiffness_per_vf(a) * a * anchor_.f, 1.0);
    const double Ft_free = p_.kt * (y[2] - n.zr);                              // Eq. (4)
    out_.acc = (n.Fnet - Fs) * n.inv_ms;                                       // Eq. (1)
    out_.Fs = Fs;
    out_.Fu = n.Fu;
    out_.Ft = std::min(Ft_free, Ft_max_);  // Eq. (5) with lift-off (MODEL.md §2)
    out_.ka = ka;
    out_.ms = n.ms;
    out_.static_load = (n.ms + p_.mu) * p_.g;
    out_.Ft_max = Ft_max_;
    out_.zr = n.zr;
    out_.d1 = n.d1;
    out_.liftoff = Ft_free >= Ft_max_;
    // The derivative here, as step()'s stage function would find it at this node and state
    // (the same expressions, so the same bits): the next step's k1 if its node is this one.
    end_rates_ = {y[1] + n.d1, out_.acc, y[3], (Fs - (out_.Ft + n.Fu)) * inv_mu_};
}

namespace {
// The first state of a step's result that is not finite (its name), or nullptr. x - x is 0
// for a finite x and NaN otherwise, so one comparison clears the common case.
const char* first_nonfinite(const Rk4State<4>& y, double uv) noexcept {
    const double probe = ((y[0] - y[0]) + (y[1] - y[1])) + ((y[2] - y[2]) + (y[3] - y[3])) + (uv - uv);
    if (probe == 0.0) return nullptr;
    if (!std::isfinite(y[0])) return "x1";
    if (!std::isfinite(y[1])) return "x2";
    if (!std::isfinite(y[2])) return "x3";
    if (!std::isfinite(y[3])) return "x4";
    if (!std::isfinite(uv)) return "uv";
    return nullptr;
}
}  // namespace

bool Plant::step(double u_cmd, double h, const Road& road) noexcept {
    if (!(h > 0.0) || !std::isfinite(h)) {
        bad_ = "h";
        return false;
    }
    if (!std::isfinite(u_cmd)) {
        bad_ = "u";
        return false;
    }
    const double u = std::clamp(u_cmd, p_.u_min, p_.u_max);
    const double t0 = t_;
    const double tm = t0 + 0.5 * h;  // the same expressions rk4_step uses
    const double t1 = t0 + h;

    // Regulator voltage at the three nodes, exact for the held command.
    const double tau = p_.tau_v, slew = p_.slew_v_per_s;
    const bool ideal_valve = tau <= 0.0 && slew <= 0.0;
    const double uv_s = ideal_valve ? u : regulator_voltage(s_.uv, u, tau, slew, 0.0);
    const double uv_m = ideal_valve ? u : regulator_voltage(s_.uv, u, tau, slew, 0.5 * h);
    const double uv_e = ideal_valve ? u : regulator_voltage(s_.uv, u, tau, slew, h);

    // Phases at t + h/2 and t + h by rotation (sin(x + y) = sin x cos y + cos x sin y), and
    // exactly every kAnchorSteps steps so that rounding cannot accumulate (|error| < 1e-14);
    // the air spring's volume factor likewise (settle()).
    const bool exact = h != rot_h_ || since_anchor_ + 1 >= kAnchorSteps;
    if (h != rot_h_) set_rotations(h);
    const Phase pm_e = exact ? exact_phase<Phase>(p_.mass_omega, t1) : rotate(pm_, rm_full_);
    const Phase pd_e = exact ? exact_phase<Phase>(w_d1_, t1) : rotate(pd_, rd_full_);

    // The start node is the last step's end node (same road, same phases, same zr) unless
    // the valve voltage changed: then its derivative, k1, is known from settle() too.
    const bool same_road = &road == last_road_;
    const bool reuse_start = same_road && end_valid_ && uv_s == end_uv_;
    const double zr0 = same_road ? last_zr_ : road.zr(t0);

    // The road at t + h/2 and t + h: its sinusoids by rotation like pm_/pd_ (exact on the
    // same steps), its base evaluated; or zr() if it has no (or too many) sinusoids.
    if (!same_road) bind_road(road);
    std::array<Phase, kMaxRoadSines> road_e;  // Phase's initialisers: all of it is defined
    double zrm, zr1;
    if (road_n_ > 0) {
        if (h != road_rot_h_) {
            road_rot_h_ = h;
            for (std::size_t i = 0; i < road_n_; ++i) {
                road_half_[i] = exact_phase<Phase>(road_sine_[i].omega, 0.5 * h);
                road_full_[i] = exact_phase<Phase>(road_sine_[i].omega, h);
            }
        }
        // zr = base(t) + sum_i A_i sin(w_i t + phi_i), summed in the order the roads' zr() sum
        // (0 + x is x); at t + h/2 only the sine of the rotated phase is needed.
        double sum_m = 0.0, sum_e = 0.0;
        for (std::size_t i = 0; i < road_n_; ++i) {
            const Phase p = road_ph_[i];
            const double A = road_sine_[i].amplitude;
            sum_m += A * (p.s * road_half_[i].c + p.c * road_half_[i].s);  // rotate(p, half).s
            road_e[i] = exact ? road_phase<Phase>(road_sine_[i], t1) : rotate(p, road_full_[i]);
            sum_e += A * road_e[i].s;
        }
        zrm = road.base(tm) + sum_m;
        zr1 = road.base(t1) + sum_e;
    } else {
        zrm = road.zr(tm);
        zr1 = road.zr(t1);
    }
    // nodes[0] is read only by the k1 evaluation, which reuse_start skips.
    Node nodes[3];
    if (!reuse_start) nodes[0] = make_node(uv_s, zr0, pm_, pd_);
    nodes[1] = make_node(uv_m, zrm, rotate(pm_, rm_half_), rotate(pd_, rd_half_));
    nodes[2] = make_node(uv_e, zr1, pm_e, pd_e);

    // The stage derivative, Eqs. (1)-(6), (12); a = x1 - x3. Everything it reads is copied
    // into the closure (one pointer away, not two), and it is inlined into the four stages
    // (GCC would otherwise call it: ~10 % of a step).
    struct Stage {
        const Node* nodes;
        const AirSpring* air;
        VolumeAnchor an;
        double cs, kt, inv_mu, Ft_max;
    };
    const Stage st{nodes, &air_, anchor_, p_.cs, p_.kt, inv_mu_, Ft_max_};
    auto rates = [st](Rk4Node node, double, const Rk4State<4>& y) noexcept __attribute__((always_inline)) -> Rk4State<4> {
        const Node& n = st.nodes[static_cast<int>(node)];
        const double a = y[0] - y[2];
        const double da = a - st.an.a;
        const double d = da * (st.an.alpha + st.an.beta * da);  // V(a)/V(a_anchor) - 1
        const double Ga = st.air->gas_stiffness_per_vf(a) * a;
        const double Fs = AirSpring::series_applies(d)
                              ? spring_force(n.K0, a, st.cs, y[1] - y[3], Ga * st.an.f,
                                             AirSpring::volume_ratio_poly(st.an.e, da))
                              : spring_force(n.K0, a, st.cs, y[1] - y[3], Ga, st.air->volume_factor(a));
        const double Ft = std::min(st.kt * (y[2] - n.zr), st.Ft_max);  // Eqs. (4)-(5), lift-off as MODEL.md §2
        return {y[1] + n.d1,                    // Eq. (12): x1' = x2 + d1
                (n.Fnet - Fs) * n.inv_ms,       // Eq. (1)
                y[3],                           // x3' = x4
                (Fs - (Ft + n.Fu)) * st.inv_mu};  // Eq. (2)
    };
    const Rk4State<4> y0{s_.x1, s_.x2, s_.x3, s_.x4};
    // One call site, so that the stages stay inlined.
    const Rk4State<4> k1 = reuse_start ? end_rates_ : rates(Rk4Node::Start, t0, y0);
    const Rk4State<4> y = rk4_step_from<4>(rates, t0, y0, k1, h);

    if (const char* bad = first_nonfinite(y, uv_e)) {
        bad_ = bad;
        return false;
    }
    bad_ = nullptr;
    s_.x1 = y[0];
    s_.x2 = y[1];
    s_.x3 = y[2];
    s_.x4 = y[3];
    s_.uv = uv_e;
    t_ = t1;
    pm_ = pm_e;
    pd_ = pd_e;
    since_anchor_ = exact ? 0 : since_anchor_ + 1;
    last_road_ = &road;
    last_zr_ = zr1;
    road_ph_ = road_e;  // the whole (fixed-size) array: cheaper than a road_n_-long memcpy call
    settle(nodes[2], y, exact);  // the outputs at the end of the step (finite: finite state and inputs)
    end_valid_ = true;
    end_uv_ = uv_e;
    return true;
}

const char* Plant::nonfinite_state() const noexcept { return bad_; }

}  // namespace suspd::sim
