// Validation of gains, valve and design model; controller-kind names.
#include <cmath>
#include <cstring>
#include <initializer_list>

#include "suspd/control/types.hpp"

namespace suspd::control {

namespace {
bool positive(double x) noexcept { return std::isfinite(x) && x > 0.0; }
bool non_negative(double x) noexcept { return std::isfinite(x) && x >= 0.0; }
}  // namespace

const char* check_gains(const Gains& g) noexcept {
    // Eq. (31): lambda > 0, eta > 0, v > 0 (all finite: NaN fails every comparison).
    if (!positive(g.lambda)) return "lambda must be finite and > 0 (Eq. 31)";
    if (!positive(g.eta)) return "eta must be finite and > 0 (Eq. 31)";
    if (!positive(g.v1)) return "v1 must be finite and > 0 (Eq. 31)";
    if (!positive(g.v2)) return "v2 must be finite and > 0 (Eq. 31)";
    if (g.switching != SwitchingKind::Sign && g.switching != SwitchingKind::Sat)
        return "switching must be sign or sat";
    if (g.switching == SwitchingKind::Sat && !positive(g.phi))
        return "phi must be finite and > 0 for the sat boundary layer";
    if (!non_negative(g.d1dot_tau)) return "d1dot_tau must be finite and >= 0";
    if (g.adaptive.enabled) {
        const AdaptiveGain& a = g.adaptive;
        if (!non_negative(a.kappa)) return "adaptive.kappa must be finite and >= 0";
        if (!non_negative(a.leakage)) return "adaptive.leakage must be finite and >= 0";
        if (!positive(a.eta_min)) return "adaptive.eta_min must be finite and > 0 (Eq. 31)";
        if (!std::isfinite(a.eta_max) || a.eta_max < a.eta_min)
            return "adaptive.eta_max must be finite and >= adaptive.eta_min";
    }
    // Regulator-lag compensation (valve_lag.hpp): every value is used even when
    // valve_tau = 0, so a later switch-on finds sane ones.
    if (!non_negative(g.valve_tau)) return "valve_tau must be finite and >= 0";
    if (!positive(g.valve_k)) return "valve_k must be finite and > 0";
    if (!non_negative(g.valve_filter_tau)) return "valve_filter_tau must be finite and >= 0";
    return nullptr;
}

const char* check_valve_range(const ValveRange& v) noexcept {
    if (!std::isfinite(v.u_min) || !std::isfinite(v.u_max) || !std::isfinite(v.u0))
        return "valve u_min, u_max and u0 must be finite";
    if (!(v.u_min < v.u_max)) return "valve u_min must be < u_max";
    if (v.u0 < v.u_min || v.u0 > v.u_max) return "valve u0 must lie in [u_min, u_max]";
    return nullptr;
}

const char* check_design_model(const DesignModel& m) noexcept {
    if (!positive(m.ms0)) return "ms0 must be finite and > 0";
    if (!non_negative(m.ks)) return "ks must be finite and >= 0";
    if (!positive(m.Aas)) return "Aas must be finite and > 0";
    if (!positive(m.kin)) return "kin must be finite and > 0";
    if (!positive(m.g())) return "g = Aas kin / ms0 must be finite and > 0";
    return nullptr;
}

const char* to_string(ControllerKind k) noexcept {
    switch (k) {
        case ControllerKind::Passive: return "passive";
        case ControllerKind::Smc: return "smc";
        case ControllerKind::SmcNdob: return "smc-ndob";
    }
    return "unknown";
}

bool parse_controller_kind(const char* s, ControllerKind& out) noexcept {
    if (s == nullptr) return false;
    for (ControllerKind k : {ControllerKind::Passive, ControllerKind::Smc, ControllerKind::SmcNdob}) {
        if (std::strcmp(s, to_string(k)) == 0) {
            out = k;
            return true;
        }
    }
    return false;
}

}  // namespace suspd::control
