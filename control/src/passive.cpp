#include "suspd/control/passive.hpp"

#include "require.hpp"
#include "suspd/control/valve_output.hpp"

namespace suspd::control {

PassiveController::PassiveController(const ValveRange& valve, const Gains& gains)
    : valve_(valve), gains_(gains) {
    detail::require(check_valve_range(valve), "PassiveController");
}

void PassiveController::reset(const ControlInput&) noexcept {}

ControlOutput PassiveController::update(const ControlInput&) noexcept {
    return valve_output(valve_.u0, valve_);  // u = u0
}

void PassiveController::set_gains(const Gains& g) noexcept {
    if (check_gains(g) == nullptr) gains_ = g;
}

}  // namespace suspd::control
