#include "suspd/realtime/pipeline.hpp"

#include "suspd/control/controller_factory.hpp"

namespace suspd::daemon {

PipelineSpec pipeline_spec(const config::DaemonConfig& cfg) {
    PipelineSpec s;
    s.rate_hz = cfg.loop.rate_hz;
    s.zero = cfg.channels.zero_samples > 0;
    s.estimator = cfg.estimator;
    s.supervisor = cfg.supervisor;
    s.model = cfg.model;
    s.gains = cfg.gains;
    control::parse_controller_kind(cfg.loop.controller.c_str(), s.controller);
    return s;
}

PipelineSpec pipeline_spec(const config::Scenario& sc, control::ControllerKind kind) {
    PipelineSpec s;
    s.rate_hz = sc.control_rate_hz;
    s.zero = false;
    s.estimator = sc.estimator;
    s.supervisor.enabled = false;
    s.supervisor.rattle_space = sc.plant.xR;
    s.model = sc.model;  // `model:`, by default the plant's nominal values
    s.gains = sc.gains;
    s.controller = kind;
    return s;
}

Pipeline::Pipeline(drivers::Daq& daq, const drivers::ChannelMap& map, const PipelineSpec& spec)
    : daq_(daq),
      rate_hz_(spec.rate_hz),
      units_(map, daq.ai_slots()),
      est_(spec.estimator, 1.0 / spec.rate_hz),
      sup_(spec.supervisor, spec.rate_hz),
      tick_(daq, units_, est_, sup_, spec.zero) {
    if (map.road_servo.enabled && daq.has_road_servo()) {
        road_.emplace(map.road_servo, spec.rate_hz);
        tick_.set_road(&*road_);
        sup_.set_road_servo(map.road_servo, spec.rate_hz);
    }
    const control::ValveRange valve{map.valve.v_min, map.valve.v_max, map.valve.bias_v};
    for (std::size_t k = 0; k < owned_.size(); ++k)
        owned_[k] = control::make_controller(static_cast<control::ControllerKind>(k), spec.model, valve, spec.gains,
                                             1.0 / spec.rate_hz);
    select(spec.controller);
}

void Pipeline::set_gains(const control::Gains& g) noexcept {
    for (auto& c : owned_) c->set_gains(g);
}

}  // namespace suspd::daemon
