#include "suspd/config/scenario.hpp"

#include <charconv>
#include <filesystem>
#include <string_view>

#include "schema.hpp"
#include "shipped_dir.hpp"
#include "suspd/config/gains_text.hpp"
#include "suspd/config/plant_file.hpp"
#include "suspd/config/plant_table.hpp"

namespace suspd::config {

namespace fs = std::filesystem;
using detail::Range;
using detail::Reader;

std::vector<std::string> scenario_names() { return detail::shipped_names("scenarios"); }

std::string resolve_scenario(const std::string& name_or_file) {
    if (name_or_file.find('/') != std::string::npos || fs::path(name_or_file).extension() == ".yaml") {
        if (!detail::path_exists(name_or_file)) throw ConfigError(name_or_file + ": no such scenario file");
        return name_or_file;
    }
    const fs::path p = detail::shipped_dir("scenarios") / (name_or_file + ".yaml");
    if (detail::path_exists(p)) return p.string();
    std::string known;
    for (const auto& n : scenario_names()) known += (known.empty() ? "" : ", ") + n;
    throw ConfigError("unknown scenario '" + name_or_file + "'; known: " + known +
                      " (or give a path to a .yaml file)");
}

control::DesignModel design_model(const sim::PlantParams& p) {
    // Eqs. (16)-(18) use the nominal mass and Table 1's Aas; kin as the plant has it.
    control::DesignModel m;
    m.ms0 = p.ms0;
    m.ks = p.ks;
    m.Aas = p.Aas;
    m.kin = p.kin;
    return m;
}

control::Gains load_gains_file(const std::string& path, const std::vector<Override>& sets) {
    return detail::guarded_load(path, [&] {
        YAML::Node root = detail::load_file(path);
        if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
        Reader r(root, path, "");
        detail::apply_overrides(root, sets);
        control::Gains g;
        detail::read_gains(r, g);
        r.finish();
        return g;
    });
}

namespace {
// Writes a plant file's values into the tree's `plant:` section ("air.D" under `air:`), as
// round-trip text so the reader sees the exact doubles. `keep_present`: a key the section
// already has wins (a scenario's own `plant:` keys over its `plant_file:`).
void merge_plant(YAML::Node& root, const PlantValues& v, bool keep_present) {
    // Fresh handles only (never `node = other`: assigning a yaml-cpp Node replaces its content).
    if (!root["plant"] || root["plant"].IsNull()) root["plant"] = YAML::Node(YAML::NodeType::Map);
    YAML::Node plant = root["plant"];
    if (!plant.IsMap()) return;  // the reader reports the section's type
    for (const auto& [key, value] : v.values) {
        const std::string_view k(key);
        const bool nested = k.starts_with("air.");
        if (nested && (!plant["air"] || plant["air"].IsNull())) plant["air"] = YAML::Node(YAML::NodeType::Map);
        YAML::Node parent = nested ? plant["air"] : plant;
        if (!parent.IsMap()) continue;
        const std::string leaf(nested ? k.substr(4) : k);
        const YAML::Node& existing = parent;
        if (keep_present && existing[leaf]) continue;
        parent[leaf] = number_text(value);
    }
}

Scenario load(const std::string& name_or_file, const ScenarioOptions& opt) {
    Scenario sc;
    sc.file = resolve_scenario(name_or_file);
    YAML::Node root = detail::load_file(sc.file);
    if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    (void)Reader(root, sc.file, "");  // the top level must be a mapping: file:line:col otherwise
    std::string gains_src = sc.file;
    if (!opt.gains_file.empty()) {
        // The gains file replaces the scenario's gains section; errors name the gains file.
        root["gains"] = detail::load_file(opt.gains_file);
        gains_src = opt.gains_file;
    }
    // Plant files: the scenario's own `plant_file:` (relative to the scenario) under its
    // `plant:` keys, then --plant over both; --set over everything.
    {
        Reader pre(root, sc.file, "");
        if (pre.has("plant_file")) {
            std::string pf = pre.string("plant_file", "");
            if (pf.empty()) pre.fail("plant_file", "must name a plant file");
            if (fs::path(pf).is_relative()) pf = (fs::path(sc.file).parent_path() / pf).string();
            merge_plant(root, load_plant_file(pf), true);
            sc.plant_file = pf;
        }
        root.remove("plant_file");
    }
    if (!opt.plant_file.empty()) {
        merge_plant(root, load_plant_file(opt.plant_file), false);
        sc.plant_file = opt.plant_file;
    }
    if (!opt.road_csv.empty()) {
        YAML::Node road(YAML::NodeType::Map);
        road["type"] = "csv";
        road["file"] = opt.road_csv;
        root["road"] = road;
    }
    detail::apply_overrides(root, opt.sets);

    Reader top(root, sc.file, "");
    sc.name = top.string("name", fs::path(sc.file).stem().string());
    sc.duration = top.number("duration", sc.duration, Range::above(0), "s");
    Reader road = top.section("road");
    detail::read_road(road, sc.road, fs::path(sc.file).parent_path().string());
    sc.road.iso.table_duration = sc.duration + 1.0;  // tabulated: the run never pays for 200 sines
    Reader plant = top.section("plant");
    detail::read_plant(plant, sc.plant);
    plant.finish();
    Reader sensors = top.section("sensors");
    detail::read_sensors(sensors, sc.sensor_level, sc.sensors);
    sensors.finish();

    Reader simr = top.section("sim");
    sc.plant_rate_hz = simr.number("plant_rate", sc.plant_rate_hz, Range::closed(100, 1e6), "Hz");
    simr.finish();

    Reader ctl = top.section("control");
    sc.control_rate_hz = ctl.number("rate", sc.control_rate_hz, Range::closed(10, 1e5), "Hz");
    if (sc.plant_rate_hz < sc.control_rate_hz)
        ctl.fail("rate", "must not exceed sim.plant_rate (" + std::to_string(sc.plant_rate_hz) + " Hz)");
    std::vector<std::string> names;
    for (auto k : sc.controllers) names.emplace_back(control::to_string(k));
    sc.controllers.clear();
    for (const auto& n : ctl.words("controllers", names)) {
        control::ControllerKind k{};
        if (!control::parse_controller_kind(n.c_str(), k))
            ctl.fail("controllers", "'" + n + "' is not a controller; allowed: passive, smc, smc-ndob");
        sc.controllers.push_back(k);
    }
    sc.feedback = ctl.choice("feedback", sc.feedback, {"estimate", "truth"});
    ctl.finish();

    // Eqs. (16)-(18): the design model, by default the plant's nominal values.
    sc.model = design_model(sc.plant);
    Reader model = top.section("model");
    detail::read_design_model(model, sc.model);
    model.finish();

    Reader gains = top.section("gains", gains_src);
    detail::read_gains(gains, sc.gains);
    gains.finish();
    Reader est = top.section("estimator");
    detail::read_estimator(est, sc.estimator);
    est.finish();
    detail::read_faults(top, "faults", sc.faults);
    Reader met = top.section("metrics");
    detail::read_metrics(met, sc.metrics_weighting);
    // The truth metrics are taken at every plant substep (sim_run.cpp).
    detail::check_weighting_rate(met, sc.metrics_weighting, sc.plant_rate_hz, "sim.plant_rate");
    met.finish();
    top.finish();
    return sc;
}
}  // namespace

Scenario load_scenario(const std::string& name_or_file, const ScenarioOptions& opt) {
    return detail::guarded_load(name_or_file, [&] { return load(name_or_file, opt); });
}

}  // namespace suspd::config
