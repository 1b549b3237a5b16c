#include "suspd/control/smc.hpp"

#include <cmath>

#include "require.hpp"
#include "suspd/control/valve_output.hpp"

namespace suspd::control {

SmcController::SmcController(const DesignModel& model, const ValveRange& valve, const Gains& gains,
                             double Ts)
    : model_(model), valve_(valve), gains_(gains), Ts_(Ts), inv_g_(1.0 / model.g()), eta_(gains.eta),
      lag_(gains, valve, Ts) {
    detail::require(check_design_model(model), "SmcController");
    detail::require(check_valve_range(valve), "SmcController");
    detail::require(check_gains(gains), "SmcController");
    detail::require(detail::check_period(Ts), "SmcController");
    adapt_.configure(gains.adaptive, Ts);
    reset(ControlInput{});
}

void SmcController::reset(const ControlInput& in) noexcept {
    eta_ = gains_.adaptive.enabled ? adapt_.initial(gains_.eta) : gains_.eta;
    lag_.reset(in.u_applied);
    reset_x1_ = in.x1;
    reset_x2_ = in.x2;
    fresh_ = true;
}

ControlOutput SmcController::update(const ControlInput& in) noexcept {
    const Gains& k = gains_;
    const double e1 = in.x1 - in.ref.xd;       // Eq. (27)
    const double e2 = in.x2 - in.ref.xd_dot;
    const double S = k.lambda * e1 + e2;       // conventional surface, no d1hat
    const double eta = k.adaptive.enabled ? adapt_.step(eta_, S) : k.eta;
    // u = g^-1 (-lambda e2 - f(x) + xd'' - eta sw(S))
    const double u = inv_g_ * (-k.lambda * e2 - model_.f(in.x1) + in.ref.xd_ddot -
                               eta * switch_value(k.switching, S, k.phi));
    // The command (Assumption 1) or, with the regulator lag, the desired regulator voltage
    // that the valve stage turns into the command (valve_lag.hpp).
    const bool same_sample = fresh_ && in.x1 == reset_x1_ && in.x2 == reset_x2_;
    ValveLagStep vs = lag_.propagate(in.u_applied, same_sample);
    lag_.command(vs, valve_.u0 + u);
    const double u_raw = vs.u_raw;
    if (!std::isfinite(u_raw) || !std::isfinite(S) || !std::isfinite(eta) || !std::isfinite(vs.uv_hat) ||
        !std::isfinite(vs.uv_f)) {
        ControlOutput bad = failed_output(valve_);
        bad.eta = eta_;
        return bad;
    }
    eta_ = eta;  // commit
    lag_.commit(vs);
    fresh_ = false;
    ControlOutput out = valve_output(u_raw, valve_);
    out.S = S;
    out.eta = eta;
    return out;  // d1hat = d2hat = 0: no observer
}

void SmcController::set_gains(const Gains& g) noexcept {
    if (check_gains(g) != nullptr) return;
    const bool was_adaptive = gains_.adaptive.enabled;
    gains_ = g;
    eta_ = eta_after_gain_change(adapt_, was_adaptive, g, eta_, Ts_);
    lag_.set_gains(g);  // uv^ kept; switching on restarts the filter (bumpless)
}

}  // namespace suspd::control
