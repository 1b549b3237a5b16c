#include "suspd/config/metric_plant.hpp"

#include <cmath>
#include <exception>

#include "suspd/config/scenario.hpp"
#include "suspd/sim/plant.hpp"

namespace suspd::config {

double MetricPlant::load() const noexcept {
    const double l = (ms + mu) * g;
    return std::isfinite(l) && l > 0.0 ? l : 1.0;
}

MetricPlant metric_plant(const DaemonConfig& cfg, const std::string& backend, bool config_loaded) {
    const sim::PlantParams table1{};
    MetricPlant p;
    p.xR = cfg.supervisor.rattle_space;
    p.kt = table1.kt;
    p.ms = cfg.model.ms0;
    p.mu = table1.mu;
    p.g = table1.g;
    p.source = std::string(config_loaded ? "ms0 of the config's design model" : "ms0 of the default design model") +
               "; kt and mu of Table 1, which no daemon config key holds";
    const std::string& ran = backend.empty() ? cfg.backend : backend;
    if (ran == "sim" && config_loaded) {
        try {
            const Scenario sc = load_scenario(cfg.sim.scenario);
            p.xR = sc.plant.xR;
            p.kt = sc.plant.kt;
            p.ms = sc.plant.ms0;
            p.mu = sc.plant.mu;
            p.g = sc.plant.g;
            p.source = "the plant of scenario " + sc.name + ", which the sim backend ran";
        } catch (const std::exception& e) {
            p.warning = "scenario " + cfg.sim.scenario + " does not load here (" + e.what() +
                        "): the design model and Table 1 used for the tyre";
        }
    }
    if (!(std::isfinite(p.xR) && p.xR > 0.0)) p.xR = 0.04;
    return p;
}

}  // namespace suspd::config
