// Sliding-mode control with the nonlinear disturbance observer, Eqs. (26)-(30):
//   S   = lambda e1 + e2 + d1^                                              Eq. (26)
//   ueq = g^-1 (-lambda (e2 + d1^) - f(x) - d2^ - d/dt d1^ + xd'')          Eq. (29)
//   un  = -g^-1 eta sw(S)                                                   Eq. (30)
//   u   = ueq + un                                                          Eq. (28)
// e1 = x1 - xd, e2 = x2 - xd' (Eq. 27). On the design model with exact d^ this gives
// S' = -eta sw(S). The observer (ndob.hpp) is fed the applied (saturated) input.
#pragma once
#include "suspd/control/ndob.hpp"
#include "suspd/control/switching.hpp"
#include "suspd/control/types.hpp"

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
};

}  // namespace suspd::control
