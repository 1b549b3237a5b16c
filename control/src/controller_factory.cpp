#include "suspd/control/controller_factory.hpp"

#include <stdexcept>

#include "suspd/control/passive.hpp"
#include "suspd/control/smc.hpp"
#include "suspd/control/smc_ndob.hpp"

namespace suspd::control {

std::unique_ptr<Controller> make_controller(ControllerKind kind, const DesignModel& model,
                                            const ValveRange& valve, const Gains& gains,
                                            double Ts) {
    switch (kind) {
        case ControllerKind::Passive: return std::make_unique<PassiveController>(valve, gains);
        case ControllerKind::Smc: return std::make_unique<SmcController>(model, valve, gains, Ts);
        case ControllerKind::SmcNdob:
            return std::make_unique<SmcNdobController>(model, valve, gains, Ts);
    }
    throw std::invalid_argument("make_controller: unknown controller kind");
}

}  // namespace suspd::control
