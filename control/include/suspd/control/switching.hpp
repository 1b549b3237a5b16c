// Switching functions of Eq. (30) and the optional adaptive switching gain.
#pragma once
#include <cmath>

#include "suspd/control/types.hpp"

namespace suspd::control {

// sign(S), the paper's literal choice: -1, 0 (only at S == 0) or +1.
// \note Real-time safe.
constexpr double sign_switch(double S) noexcept {
    return S > 0.0 ? 1.0 : (S < 0.0 ? -1.0 : 0.0);
}

// Boundary layer sat(S/phi): linear inside |S| <= phi, sign(S) outside (phi > 0).
// A NaN S stays NaN, so the caller's finiteness check still sees it.
// \note Real-time safe.
constexpr double sat_switch(double S, double phi) noexcept {
    const double r = S / phi;
    return r > 1.0 ? 1.0 : (r < -1.0 ? -1.0 : r);
}

// \note Real-time safe.
constexpr double switch_value(SwitchingKind kind, double S, double phi) noexcept {
    return kind == SwitchingKind::Sign ? sign_switch(S) : sat_switch(S, phi);
}

// Adaptive switching gain: eta' = kappa |S| - leakage (eta - eta_min), clamped to
// [eta_min, eta_max]. Stateless: the controller holds eta and commits it only when the
// whole tick is finite. |S| is held over the tick and the linear ODE solved exactly, so
// the update is stable for any leakage * Ts:
//   eta+ = eta_min + e^(-l Ts) (eta - eta_min) + kappa |S| (1 - e^(-l Ts)) / l,
// which tends to eta + kappa |S| Ts as l -> 0.
class AdaptiveGainIntegrator {
public:
    // \note Real-time safe (two exp calls, no allocation). Ts > 0; a checked AdaptiveGain.
    void configure(const AdaptiveGain& a, double Ts) noexcept {
        a_ = a;
        const double x = a.leakage * Ts;
        decay_ = std::exp(-x);
        // (1 - e^(-x)) / leakage, written via expm1 so leakage -> 0 gives Ts.
        input_weight_ = x > 0.0 ? -std::expm1(-x) / a.leakage : Ts;
    }
    // The gain to start from: the fixed eta, clamped into the adaptive bounds.
    // \note Real-time safe.
    double initial(double eta_fixed) const noexcept { return clamp(eta_fixed); }
    // One tick of the law above. \note Real-time safe.
    double step(double eta, double S) const noexcept {
        const double next = a_.eta_min + decay_ * (eta - a_.eta_min) +
                            a_.kappa * std::fabs(S) * input_weight_;
        return clamp(next);
    }
    double clamp(double eta) const noexcept {
        return eta < a_.eta_min ? a_.eta_min : (eta > a_.eta_max ? a_.eta_max : eta);
    }

private:
    AdaptiveGain a_{};
    double decay_ = 1.0;
    double input_weight_ = 0.0;
};

// After a gain change: the switching gain to continue with. Fixed eta, or (adaptive) the
// gain in use carried into the new bounds, so a retune never steps the control.
// \note Real-time safe.
inline double eta_after_gain_change(AdaptiveGainIntegrator& adapt, bool was_adaptive, const Gains& g,
                                    double eta_now, double Ts) noexcept {
    adapt.configure(g.adaptive, Ts);
    if (!g.adaptive.enabled) return g.eta;
    return adapt.clamp(was_adaptive ? eta_now : g.eta);
}

}  // namespace suspd::control
