#include "suspd/daemon/pipeline.hpp"

#include "suspd/control/controller_factory.hpp"

namespace suspd::daemon {

Pipeline::Pipeline(drivers::Daq& daq, const drivers::ChannelMap& map, const PipelineSpec& spec)
    : units_(map, daq.ai_slots()),
      est_(spec.estimator, 1.0 / spec.rate_hz),
      sup_(spec.supervisor),
      tick_(daq, units_, est_, sup_, spec.zero) {
    const control::ValveRange valve{map.valve.v_min, map.valve.v_max, map.valve.bias_v};
    for (std::size_t k = 0; k < owned_.size(); ++k)
        owned_[k] = control::make_controller(static_cast<control::ControllerKind>(k), spec.model, valve, spec.gains,
                                             1.0 / spec.rate_hz);
}

std::array<control::Controller*, 3> Pipeline::controllers() noexcept {
    return {owned_[0].get(), owned_[1].get(), owned_[2].get()};
}

drivers::SimDaqConfig sim_daq_config(const config::Scenario& sc, double control_rate_hz) {
    drivers::SimDaqConfig dc;
    dc.plant = sc.plant;
    dc.sensors = sc.sensors;
    dc.plant_rate_hz = sc.plant_rate_hz;
    dc.control_rate_hz = control_rate_hz;
    dc.faults = sc.faults;
    return dc;
}

}  // namespace suspd::daemon
