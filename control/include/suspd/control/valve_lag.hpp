// Compensation of the pressure regulator's first-order lag (docs/valve-lag.md).
//
// The paper's design model assumes the spring pressure follows the valve voltage at once
// (Assumption 1, P = kin u, Eq. 9). A proportional pressure regulator filling an air spring
// lags instead; the design model augmented with its state uv (MODEL.md §2's optional lag) is
//   x1' = x2 + d1,   x2' = f(x) + g (uv - u0) + d2,   uv' = (u - uv) / tau.
// This stage sits between a law of the paper (which now gives the *desired regulator
// voltage* uv*, a virtual control) and the valve:
//  (a) uv^, the controller's estimate of the regulator voltage, propagated from the
//      (saturated) voltage actually applied, exactly under the zero-order hold of the DAC:
//        uv^_k = u_{k-1} + (uv^_{k-1} - u_{k-1}) b,   b = e^(-Ts/tau);
//      its mean over the last period is what the observer of Eq. (19) is fed;
//  (b) dynamic surface control (Swaroop, Hedrick, Yip & Gerdes, IEEE TAC 45(10), 2000) on
//      the valve state: uv* through a first-order filter (time constant tau_f) gives uv_f and
//      its derivative without differentiating the law analytically;
//  (c) the backstepping step on the valve state (Krstic, Kanellakopoulos & Kokotovic,
//      Nonlinear and Adaptive Control Design, Wiley 1995: integrator backstepping): z = uv^ - uv_f,
//        u = uv^ + tau (uv_f' - k z)                    (continuous form; z' = -k z),
//      implemented in its exact discrete form on the zero-order-hold valve model,
//        u_k = uv^_k + (D uv_f,k - (1 - e^(-k Ts)) z_k) / (1 - b),
//      D uv_f the backward difference of uv_f, so that uv^_{k+1} - uv^_k = D uv_f,k -
//      (1 - e^(-k Ts)) z_k: the tracking error decays as e^(-k t) at the samples for any
//      k Ts, and (1 - b)/Ts -> 1/tau, (1 - e^(-k Ts))/Ts -> k recover the continuous form.
// Unsaturated, uv^ is a linear function of u, and the whole stage reduces to the lead-lag
// u = (1 + tau s)/(1 + tau_f s) uv*, whatever k: k only shapes the recovery from saturation
// (anti-windup: uv^ follows the saturated u, so z measures what the valve could not do).
// tau = 0 disables the stage: u = uv*, the paper's law, bit for bit.
//
// Pure, fixed-size, no allocation, never throws.
#pragma once

#include "suspd/control/types.hpp"

namespace suspd::control {

// One tick's computation; committed by ValveLag::commit when the caller's tick is finite.
struct ValveLagStep {
    double uv_hat = 5.0;    // V, regulator voltage estimate at this sample
    double uv_mean = 5.0;   // V, its mean over the last period (what the valve applied)
    double uv_star = 5.0;   // V, desired regulator voltage (the law's output, clamped)
    double uv_f = 5.0;      // V, uv* through the DSC filter
    double z = 0.0;         // V, uv^ - uv_f
    double u_raw = 5.0;     // V, the command before the valve clamp
};

class ValveLag {
public:
    // tau >= 0 (0: off), k > 0, tau_f >= 0, Ts > 0, all finite (check_gains/the caller).
    // \note Real-time safe (a few exponentials).
    ValveLag(const Gains& g, const ValveRange& valve, double Ts) noexcept;

    bool enabled() const noexcept { return tau_ > 0.0; }
    // The regulator is taken to have settled at the voltage applied last; the filter starts
    // there too (no derivative). \note Real-time safe.
    void reset(double u_applied) noexcept;
    // Propagate uv^ over the period just ended (u_applied held over it). With
    // `same_sample` (the tick right after reset() on the reset sample) no time passes.
    // \note Real-time: part of the loop tick.
    ValveLagStep propagate(double u_applied, bool same_sample) const noexcept;
    // Turn the law's desired regulator voltage (u0 + u of Eqs. 28-30) into the command.
    // With the stage off the command is uv_star_raw itself (unclamped: the caller clamps).
    // The first command after reset() or after switching the stage on starts the filter at
    // uv* (no derivative). \note Real-time: part of the loop tick.
    void command(ValveLagStep& s, double uv_star_raw) const noexcept;
    // \note Real-time safe. The caller has checked the step is finite.
    void commit(const ValveLagStep& s) noexcept;
    // New tau, k, tau_f: coefficients recomputed, uv^ kept (it is the valve's state, not a
    // gain); switching the stage on restarts the filter at the last desired voltage, so the
    // first command carries no derivative kick (bumpless). \note Real-time safe.
    void set_gains(const Gains& g) noexcept;

    double uv_hat() const noexcept { return uv_hat_; }
    double uv_f() const noexcept { return uv_f_; }
    double tau() const noexcept { return tau_; }

private:
    void coefficients(const Gains& g) noexcept;

    ValveRange valve_;
    double Ts_;
    double tau_ = 0.0;
    double b_ = 0.0;            // e^(-Ts/tau)
    double one_minus_b_ = 1.0;  // 1 - b, via expm1
    double mean_w_ = 0.0;       // (1 - b) tau / Ts: weight of (uv^ - u) in the period's mean
    double kz_ = 0.0;           // 1 - e^(-k Ts)
    double lp_ = 0.0;           // e^(-Ts/tau_f) of the DSC filter (0: no filter)
    double uv_hat_ = 5.0;
    double uv_f_ = 5.0;
    double uv_star_ = 5.0;      // last desired voltage (restart point of the filter)
    bool restart_ = true;       // next command() starts the filter at uv*
};

}  // namespace suspd::control
