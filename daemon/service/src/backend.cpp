#include "suspd/service/backend.hpp"

#include "suspd/config/scenario.hpp"
#include "suspd/config/sim_bench.hpp"
#include "suspd/drivers/comedi_api.hpp"
#include "suspd/drivers/comedi_daq.hpp"
#include "suspd/drivers/sim_daq.hpp"

namespace suspd::daemon {

std::unique_ptr<drivers::Daq> make_daq(const config::DaemonConfig& cfg, const std::string& backend) {
    if (backend == "comedi")
        return std::make_unique<drivers::ComediDaq>(drivers::real_comedi_api(), cfg.loop.rate_hz);
    // The simulated bench: the scenario's plant, road, sensor realism and faults, behind
    // the bench's own channel map, advancing one period per tick.
    const config::Scenario sc = config::load_scenario(cfg.sim.scenario);
    const drivers::SimDaqConfig dc = config::sim_daq_config(sc, cfg.loop.rate_hz);
    std::unique_ptr<sim::Road> road = config::make_road(sc.road);
    if (cfg.sim.repeat) road = sim::make_repeating_road(std::move(road), sc.duration);
    return std::make_unique<drivers::SimDaq>(dc, std::shared_ptr<const sim::Road>(std::move(road)));
}

}  // namespace suspd::daemon
