// Sliding-mode control with the nonlinear disturbance observer, Eqs. (26)-(30):
//   S   = lambda e1 + e2 + d1^                                              Eq. (26)
//   ueq = g^-1 (-lambda (e2 + d1^) - f(x) - d2^ - d/dt d1^ + xd'')          Eq. (29)
//   un  = -g^-1 eta sw(S)                                                   Eq. (30)
//   u   = ueq + un                                                          Eq. (28)
// e1 = x1 - xd, e2 = x2 - xd' (Eq. 27). On the design model with exact d^ this gives
// S' = -eta sw(S). The observer (ndob.hpp) is fed the applied (saturated) input.
// With gains.valve_tau > 0 (valve_lag.hpp, docs/valve-lag.md) the design model carries the
// regulator's lag: the observer is fed the estimated regulator voltage uv^ instead, the law
// above gives the desired regulator voltage uv* = u0 + u, and a dynamic-surface/backstepping
// step on the valve state turns it into the command. valve_tau = 0 is the paper's law.
#pragma once
#include "suspd/control/ndob.hpp"
#include "suspd/control/switching.hpp"
#include "suspd/control/types.hpp"
#include "suspd/control/valve_lag.hpp"

namespace suspd::control {

class SmcNdobController final : public Controller {
public:
    // Throws std::invalid_argument on invalid model, valve, gains or Ts (seconds).
    // \note Not real-time safe.
    SmcNdobController(const DesignModel& model, const ValveRange& valve, const Gains& gains,
                      double Ts);

    ControllerKind kind() const noexcept override { return ControllerKind::SmcNdob; }
    // Observer at h(0) = -v x(0) (d^ = 0), adaptive gain at its start. \note Real-time safe.
    void reset(const ControlInput& in) noexcept override;
    // One period after the previous reset()/update(). \note Real-time: part of the loop tick.
    ControlOutput update(const ControlInput& in) noexcept override;
    // Invalid gains (check_gains() != nullptr) are ignored; d^ stays continuous across a
    // change of v. \note Real-time safe.
    void set_gains(const Gains& g) noexcept override;
    const Gains& gains() const noexcept override { return gains_; }

    const Ndob& observer() const noexcept { return ndob_; }
    // The regulator-lag stage (its uv^ follows the applied voltage even when it is off).
    const ValveLag& valve_lag() const noexcept { return lag_; }
    // The switching gain the next tick starts from.
    double eta() const noexcept { return eta_; }

private:
    DesignModel model_;
    ValveRange valve_;
    Gains gains_;
    double Ts_;
    double inv_g_;
    Ndob ndob_;
    AdaptiveGainIntegrator adapt_;
    double eta_;
    ValveLag lag_;
    double reset_x1_ = 0.0, reset_x2_ = 0.0;  // the reset sample (no time passes on it)
    bool fresh_ = true;                        // no update since reset()
};

}  // namespace suspd::control
