#include "suspd/control/smc_ndob.hpp"

#include <cmath>

#include "require.hpp"
#include "suspd/control/valve_output.hpp"

namespace suspd::control {

SmcNdobController::SmcNdobController(const DesignModel& model, const ValveRange& valve,
                                     const Gains& gains, double Ts)
    : model_(model),
      valve_(valve),
      gains_(gains),
      Ts_(Ts),
      inv_g_(1.0 / model.g()),
      ndob_(model, gains.v1, gains.v2, gains.d1dot_tau, Ts),
      eta_(gains.eta),
      lag_(gains, valve, Ts) {
    detail::require(check_design_model(model), "SmcNdobController");
    detail::require(check_valve_range(valve), "SmcNdobController");
    detail::require(check_gains(gains), "SmcNdobController");
    detail::require(detail::check_period(Ts), "SmcNdobController");
    adapt_.configure(gains.adaptive, Ts);
    reset(ControlInput{});
}

void SmcNdobController::reset(const ControlInput& in) noexcept {
    ndob_.reset(in.x1, in.x2);
    eta_ = gains_.adaptive.enabled ? adapt_.initial(gains_.eta) : gains_.eta;
    lag_.reset(in.u_applied);
    reset_x1_ = in.x1;
    reset_x2_ = in.x2;
    fresh_ = true;
}

ControlOutput SmcNdobController::update(const ControlInput& in) noexcept {
    const Gains& k = gains_;
    // Everything goes into temporaries first; nothing is committed unless all is finite.
    // The regulator voltage over the last period: the applied voltage itself (Assumption 1),
    // or, with the lag in the design model, the estimate's mean over the period
    // (valve_lag.hpp (a)), so the observer does not take the lag for a disturbance.
    const bool same_sample = fresh_ && in.x1 == reset_x1_ && in.x2 == reset_x2_;
    ValveLagStep vs = lag_.propagate(in.u_applied, same_sample);
    const double du = lag_.enabled() ? vs.uv_mean - valve_.u0 : in.u_applied - valve_.u0;
    const NdobState obs = ndob_.predict(in.x1, in.x2, du);
    const double e1 = in.x1 - in.ref.xd;  // Eq. (27)
    const double e2 = in.x2 - in.ref.xd_dot;
    const double S = k.lambda * e1 + e2 + obs.d1hat;  // Eq. (26)
    const double eta = k.adaptive.enabled ? adapt_.step(eta_, S) : k.eta;
    // Eq. (29): equivalent control.
    const double ueq = inv_g_ * (-k.lambda * (e2 + obs.d1hat) - model_.f(in.x1) - obs.d2hat -
                                 obs.d1hat_dot + in.ref.xd_ddot);
    // Eq. (30): switching control.
    const double un = -inv_g_ * eta * switch_value(k.switching, S, k.phi);
    // Eq. (28), plus the bias: the command (Assumption 1) or the desired regulator voltage
    // uv*, which the valve stage turns into the command (valve_lag.hpp (b), (c)).
    lag_.command(vs, valve_.u0 + ueq + un);
    const double u_raw = vs.u_raw;

    const bool finite = std::isfinite(u_raw) && std::isfinite(S) && std::isfinite(eta) &&
                        std::isfinite(obs.h1) && std::isfinite(obs.h2) &&
                        std::isfinite(obs.d1hat_dot) && std::isfinite(vs.uv_hat) &&
                        std::isfinite(vs.uv_f);
    if (!finite) {
        ControlOutput bad = failed_output(valve_);
        bad.d1hat = ndob_.state().d1hat;
        bad.d2hat = ndob_.state().d2hat;
        bad.eta = eta_;
        return bad;
    }
    ndob_.commit(obs);
    eta_ = eta;
    lag_.commit(vs);
    fresh_ = false;

    ControlOutput out = valve_output(u_raw, valve_);
    out.S = S;
    out.d1hat = obs.d1hat;
    out.d2hat = obs.d2hat;
    out.eta = eta;
    return out;
}

void SmcNdobController::set_gains(const Gains& g) noexcept {
    if (check_gains(g) != nullptr) return;
    const bool was_adaptive = gains_.adaptive.enabled;
    gains_ = g;
    ndob_.set_gains(g.v1, g.v2, g.d1dot_tau);
    eta_ = eta_after_gain_change(adapt_, was_adaptive, g, eta_, Ts_);
    lag_.set_gains(g);  // uv^ kept; switching on restarts the filter (bumpless)
}

}  // namespace suspd::control
