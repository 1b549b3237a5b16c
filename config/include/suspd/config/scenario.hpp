// A scenario file (config/scenarios/*.yaml): road, plant, sensor realism, rates, gains.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "suspd/config/error.hpp"
#include "suspd/control/estimator.hpp"
#include "suspd/control/iso2631.hpp"
#include "suspd/control/types.hpp"
#include "suspd/drivers/sim_faults.hpp"
#include "suspd/sim/plant.hpp"
#include "suspd/sim/road.hpp"
#include "suspd/sim/sensors.hpp"

namespace suspd::config {

struct RoadSpec {
    std::string type = "bump";  // sine | bump | iso8608 | csv
    sim::SineRoadParams sine{};
    sim::BumpRoadParams bump{};
    sim::Iso8608RoadParams iso{};
    std::string csv;            // path, for type csv
};
std::unique_ptr<sim::Road> make_road(const RoadSpec& r);

struct Scenario {
    std::string name;
    std::string file;                 // where it was loaded from
    std::string plant_file;           // the plant file(s) applied, "" if none (for messages)
    double duration = 15.0;           // s
    RoadSpec road{};
    sim::PlantParams plant{};
    std::string sensor_level = "ideal";
    sim::SensorParams sensors{};
    double plant_rate_hz = 10000.0;
    double control_rate_hz = 1000.0;
    std::vector<control::ControllerKind> controllers{control::ControllerKind::Passive,
                                                     control::ControllerKind::Smc,
                                                     control::ControllerKind::SmcNdob};
    // The controller's design model, Eqs. (16)-(18) (`model:`; defaults: the plant's ms0, ks,
    // Aas, kin). Separate from the plant so a study can hold the plant's mass elsewhere while
    // the controller keeps the nominal one (suspd tune --mass).
    control::DesignModel model{};
    control::Gains gains{};
    control::EstimatorParams estimator{};
    std::string feedback = "estimate";  // estimate | truth (true-state feedback, for studies)
    std::vector<drivers::Fault> faults;
    // `metrics.weighting`: the paper's Eq. (46) by default, so `suspd sim` is the paper's
    // comparison; iso2631-wk / iso2631-wd need sim.plant_rate >= 500 Hz.
    control::Weighting metrics_weighting = control::Weighting::PaperEq46;
};

// Resolves NAME (config/scenarios/NAME.yaml) or a path to a file.
std::string resolve_scenario(const std::string& name_or_file);
// The names of the scenarios shipped in config/scenarios/.
std::vector<std::string> scenario_names();

struct ScenarioOptions {
    std::string gains_file;            // replaces the scenario's gains (same schema as the daemon's)
    std::string road_csv;              // replaces the scenario's road by a t,zr file
    std::vector<Override> sets;        // --set key=value, applied last
    std::string plant_file;            // plant file (config/plant_file.hpp) over the scenario's plant
};
// Throws ConfigError with file:line:col, key and allowed range.
Scenario load_scenario(const std::string& name_or_file, const ScenarioOptions& opt = {});

// A gains file: the `gains:` schema at top level (lambda, eta, v1, v2, switching, phi, ...).
control::Gains load_gains_file(const std::string& path, const std::vector<Override>& sets = {});
// The design model the controller is built on, consistent with the plant's nominal values.
control::DesignModel design_model(const sim::PlantParams& p);

}  // namespace suspd::config
