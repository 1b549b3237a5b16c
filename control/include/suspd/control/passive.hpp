// Passive suspension: the valve stays at its bias voltage, u = u0 (MODEL.md §4).
#pragma once
#include "suspd/control/types.hpp"

namespace suspd::control {

class PassiveController final : public Controller {
public:
    // Throws std::invalid_argument on an invalid valve range. \note Not real-time safe.
    PassiveController(const ValveRange& valve, const Gains& gains);

    ControllerKind kind() const noexcept override { return ControllerKind::Passive; }
    // \note Real-time safe. Nothing to re-initialise.
    void reset(const ControlInput& in) noexcept override;
    // \note Real-time: part of the loop tick. Always u_cmd = u0, ok = true: the input is not
    // used, so it cannot make the output non-finite.
    ControlOutput update(const ControlInput& in) noexcept override;
    // Kept only so gains() reports them; invalid gains are ignored. \note Real-time safe.
    void set_gains(const Gains& g) noexcept override;
    const Gains& gains() const noexcept override { return gains_; }

private:
    ValveRange valve_;
    Gains gains_;
};

}  // namespace suspd::control
