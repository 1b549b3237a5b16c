// Builds the controller of a given kind (allocates: call at configure time only).
#pragma once
#include <memory>

#include "suspd/control/types.hpp"

namespace suspd::control {

// \note Not real-time safe (allocates once). Ts is the control period in seconds.
// Throws std::invalid_argument (message names the offending value) when the model, valve,
// gains (check_gains) or Ts are invalid; the passive controller checks only the valve.
std::unique_ptr<Controller> make_controller(ControllerKind kind, const DesignModel& model,
                                            const ValveRange& valve, const Gains& gains,
                                            double Ts);

}  // namespace suspd::control
