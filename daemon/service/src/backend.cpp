#include "suspd/service/backend.hpp"

#include "suspd/config/scenario.hpp"
#include "suspd/config/sim_bench.hpp"
#include "suspd/drivers/comedi_api.hpp"
#include "suspd/drivers/comedi_daq.hpp"
#include "suspd/drivers/replay_daq.hpp"
#include "suspd/drivers/sim_daq.hpp"
#include "suspd/recording/replay_input.hpp"

namespace suspd::daemon {

std::unique_ptr<drivers::Daq> make_daq(const config::DaemonConfig& cfg, const std::string& backend,
                                       const std::string& replay_from) {
    if (backend == "comedi")
        return std::make_unique<drivers::ComediDaq>(drivers::real_comedi_api(), cfg.loop.rate_hz);
    if (backend == "replay") {
        // The recorded calibration converts the recorded codes; the file is read ahead on
        // its own thread so that the loop's only I/O stays the (replayed) DAQ.
        try {
            RecordingReader rd;
            if (!rd.open(replay_from)) throw drivers::DaqError(rd.error());
            drivers::ReplayDaqConfig rc = replay_daq_config(parse_recorded_setup(rd.header_json()));
            rc.control_rate_hz = cfg.loop.rate_hz;
            return std::make_unique<drivers::ReplayDaq>(rc, std::make_unique<PrefetchedRecording>(replay_from));
        } catch (const drivers::DaqError& e) {
            throw drivers::DaqError("--replay-from " + replay_from + ": " + e.what());
        } catch (const std::runtime_error& e) {
            throw drivers::DaqError("--replay-from " + replay_from + ": " + e.what());
        }
    }
    // The simulated bench: the scenario's plant, road, sensor realism and faults, behind
    // the bench's own channel map, advancing one period per tick.
    config::ScenarioOptions opt;
    opt.plant_file = cfg.sim.plant_file;
    const config::Scenario sc = config::load_scenario(cfg.sim.scenario, opt);
    drivers::SimDaqConfig dc = config::sim_daq_config(sc, cfg.loop.rate_hz);
    dc.servo = cfg.sim.servo;
    dc.use_servo = cfg.sim.road == "servo";  // the road plate's drive, when the map has a road servo
    std::unique_ptr<sim::Road> road = config::make_road(sc.road);
    if (cfg.sim.repeat) road = sim::make_repeating_road(std::move(road), sc.duration);
    return std::make_unique<drivers::SimDaq>(dc, std::shared_ptr<const sim::Road>(std::move(road)));
}

}  // namespace suspd::daemon
