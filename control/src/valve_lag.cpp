// Regulator-lag compensation (valve_lag.hpp, docs/valve-lag.md).
#include "suspd/control/valve_lag.hpp"

#include <cmath>

namespace suspd::control {

namespace {
double clamp_to(double u, const ValveRange& v) noexcept {
    return u > v.u_max ? v.u_max : (u < v.u_min ? v.u_min : u);
}
}  // namespace

ValveLag::ValveLag(const Gains& g, const ValveRange& valve, double Ts) noexcept : valve_(valve), Ts_(Ts) {
    coefficients(g);
    reset(valve.u0);
}

void ValveLag::coefficients(const Gains& g) noexcept {
    tau_ = g.valve_tau;
    if (tau_ > 0.0) {
        // Exact zero-order-hold solution of uv' = (u - uv)/tau over one period (MODEL.md §2's
        // regulator lag): uv(Ts) = u + (uv(0) - u) b, b = e^(-Ts/tau).
        one_minus_b_ = -std::expm1(-Ts_ / tau_);
        b_ = 1.0 - one_minus_b_;
        // Mean over the period: (1/Ts) int_0^Ts (u + (uv0 - u) e^(-t/tau)) dt
        //                     = u + (uv0 - u) (1 - b) tau / Ts.
        mean_w_ = one_minus_b_ * tau_ / Ts_;
    } else {
        one_minus_b_ = 1.0;
        b_ = 0.0;
        mean_w_ = 0.0;
    }
    // Per-sample decay e^(-k Ts) of the valve tracking error z (the backstepping gain k).
    kz_ = -std::expm1(-g.valve_k * Ts_);
    // DSC filter tau_f uv_f' = uv* - uv_f, uv* held over the period (exact); tau_f = 0: none.
    lp_ = g.valve_filter_tau > 0.0 ? std::exp(-Ts_ / g.valve_filter_tau) : 0.0;
}

void ValveLag::reset(double u_applied) noexcept {
    uv_hat_ = u_applied;
    uv_f_ = u_applied;
    uv_star_ = u_applied;
    restart_ = true;
}

ValveLagStep ValveLag::propagate(double u_applied, bool same_sample) const noexcept {
    ValveLagStep s;
    if (!enabled()) {  // Assumption 1: the regulator follows the command at once
        s.uv_hat = u_applied;
        s.uv_mean = u_applied;
        return s;
    }
    if (same_sample) {  // no time has passed since reset()
        s.uv_hat = uv_hat_;
        s.uv_mean = uv_hat_;
        return s;
    }
    // (a) The applied (saturated) voltage drives the estimate: anti-windup by construction.
    const double e = uv_hat_ - u_applied;
    s.uv_hat = u_applied + e * b_;
    s.uv_mean = u_applied + e * mean_w_;
    return s;
}

void ValveLag::command(ValveLagStep& s, double uv_star_raw) const noexcept {
    if (!enabled()) {  // the paper's law: the command is the law's output
        s.uv_star = uv_star_raw;
        s.uv_f = uv_star_raw;
        s.z = 0.0;
        s.u_raw = uv_star_raw;
        return;
    }
    // The regulator's output cannot leave the valve range: ask for a reachable voltage.
    s.uv_star = clamp_to(uv_star_raw, valve_);
    // (b) Dynamic surface control (Swaroop, Hedrick, Yip & Gerdes, IEEE TAC 45(10), 2000):
    // a first-order filter of the virtual control; its backward difference is the derivative
    // the law uses, instead of differentiating Eqs. (28)-(30) analytically.
    const double prev = restart_ ? s.uv_star : uv_f_;
    s.uv_f = restart_ ? s.uv_star : lp_ * prev + (1.0 - lp_) * s.uv_star;
    const double d_uv_f = s.uv_f - prev;
    // (c) Integrator backstepping on the valve state (Krstic, Kanellakopoulos & Kokotovic,
    // Nonlinear and Adaptive Control Design, 1995): z = uv^ - uv_f, u = uv^ + tau (uv_f' - k z),
    // in the exact discrete form of the ZOH valve model:
    //   uv^_{k+1} - uv^_k = (1 - b)(u_k - uv^_k) = D uv_f - (1 - e^(-k Ts)) z.
    s.z = s.uv_hat - s.uv_f;
    s.u_raw = s.uv_hat + (d_uv_f - kz_ * s.z) / one_minus_b_;
}

void ValveLag::commit(const ValveLagStep& s) noexcept {
    uv_hat_ = s.uv_hat;
    uv_f_ = s.uv_f;
    uv_star_ = s.uv_star;
    restart_ = false;
}

void ValveLag::set_gains(const Gains& g) noexcept {
    const bool was_enabled = enabled();
    coefficients(g);
    if (enabled() && !was_enabled) {
        // Off until now, the regulator was modelled as following at once: it sits at the
        // last command. The filter restarts at the next uv* (no derivative kick).
        uv_f_ = uv_star_;
        restart_ = true;
    }
}

}  // namespace suspd::control
