// Conventional sliding-mode control, the paper's comparison (MODEL.md §4):
//   S = lambda e1 + e2,   u = g^-1 (-lambda e2 - f(x) + xd'' - eta sw(S)),
// with e1 = x1 - xd, e2 = x2 - xd' (Eq. 27). No observer: d1hat = d2hat = 0 in the output.
// gains.valve_tau > 0 adds the same regulator-lag stage as SMC-NDOB's (valve_lag.hpp): the
// law gives the desired regulator voltage, the stage the command. 0: the paper's law.
#pragma once
#include "suspd/control/switching.hpp"
#include "suspd/control/types.hpp"
#include "suspd/control/valve_lag.hpp"

namespace suspd::control {

class SmcController final : public Controller {
public:
    // Throws std::invalid_argument on invalid model, valve, gains or Ts (seconds).
    // \note Not real-time safe.
    SmcController(const DesignModel& model, const ValveRange& valve, const Gains& gains, double Ts);

    ControllerKind kind() const noexcept override { return ControllerKind::Smc; }
    // Restarts the adaptive gain (if enabled) at its initial value. \note Real-time safe.
    void reset(const ControlInput& in) noexcept override;
    // \note Real-time: part of the loop tick.
    ControlOutput update(const ControlInput& in) noexcept override;
    // Invalid gains (check_gains() != nullptr) are ignored. \note Real-time safe.
    void set_gains(const Gains& g) noexcept override;
    const Gains& gains() const noexcept override { return gains_; }
    // The switching gain the next tick starts from.
    double eta() const noexcept { return eta_; }
    const ValveLag& valve_lag() const noexcept { return lag_; }

private:
    DesignModel model_;
    ValveRange valve_;
    Gains gains_;
    double Ts_;
    double inv_g_;
    AdaptiveGainIntegrator adapt_;
    double eta_;
    ValveLag lag_;
    double reset_x1_ = 0.0, reset_x2_ = 0.0;  // the reset sample (no time passes on it)
    bool fresh_ = true;                        // no update since reset()
};

}  // namespace suspd::control
