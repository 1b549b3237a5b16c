// Plant files (suspd identify's output): loading with file:line errors, the order in which
// a scenario's plant_file:, its plant: keys, --plant and --set apply, the `model:` section,
// and whole gain files written by gains_file_text loading back exactly.
#include <catch2/catch.hpp>

#include <filesystem>

#include "suspd/config/daemon_config.hpp"
#include "suspd/config/gains_text.hpp"
#include "suspd/config/plant_file.hpp"
#include "suspd/config/plant_table.hpp"
#include "suspd/config/scenario.hpp"
#include "test_util.hpp"

using namespace suspd;
using suspd_test::config_error_of;
using suspd_test::write_file;

TEST_CASE("plant file: values are read in file order against the loader's bounds") {
    const std::string f = write_file("suspd-plant-file", "ok.yaml", "ms0: 40.25\ncs: 300\nair:\n  V0: 8.0e-4\ntau_v: 0.024\n");
    const config::PlantValues v = config::load_plant_file(f);
    REQUIRE(v.values.size() == 4);
    // Table order, not file order: the table is the one list.
    CHECK(v.values[0] == std::pair<std::string, double>{"ms0", 40.25});
    sim::PlantParams p;
    config::apply_plant_values(v, p);
    CHECK(p.ms0 == 40.25);
    CHECK(p.cs == 300.0);
    CHECK(p.tau_v == 0.024);
    CHECK(p.air.V0 == 8.0e-4);
    CHECK(p.kt == sim::PlantParams{}.kt);
}

TEST_CASE("plant file: a wrong key, a value out of bounds or a missing file names file:line and the cause") {
    const std::string bad_key = write_file("suspd-plant-file", "key.yaml", "ms0: 40\nmss0: 3\n");
    CHECK_THAT(config_error_of([&] { config::load_plant_file(bad_key); }),
               Catch::Contains("key.yaml:2:1") && Catch::Contains("did you mean 'ms0'"));
    const std::string bad_value = write_file("suspd-plant-file", "value.yaml", "cs: -3\n");
    CHECK_THAT(config_error_of([&] { config::load_plant_file(bad_value); }),
               Catch::Contains("value.yaml:1:5") && Catch::Contains("cs"));
    const std::string nan_value = write_file("suspd-plant-file", "nan.yaml", "kt: .nan\n");
    CHECK_THAT(config_error_of([&] { config::load_plant_file(nan_value); }), Catch::Contains("nan.yaml:1"));
    CHECK_THAT(config_error_of([] { config::load_plant_file("/nonexistent/plant.yaml"); }),
               Catch::Contains("/nonexistent/plant.yaml"));
    const std::string list = write_file("suspd-plant-file", "list.yaml", "- 1\n- 2\n");
    CHECK_THAT(config_error_of([&] { config::load_plant_file(list); }), Catch::Contains("list.yaml"));
}

TEST_CASE("plant file: plant_file_text round-trips every bench parameter exactly") {
    sim::PlantParams p;
    p.ms0 = 40.123456789012345;
    p.cs = 1.0 / 3.0;
    p.tau_v = 0.0241;
    p.air.gamma = 1.3333333333333333;
    std::vector<std::string> keys;
    for (const config::PlantField& f : config::plant_fields())
        if (f.bench) keys.emplace_back(f.key);
    const std::string text = config::plant_file_text(p, keys, "made by a test\n\nsecond line");
    CHECK(text.rfind("# made by a test\n#\n# second line\n", 0) == 0);
    const std::string f = write_file("suspd-plant-file", "round.yaml", text);
    sim::PlantParams q;
    config::apply_plant_values(config::load_plant_file(f), q);
    for (const config::PlantField& fld : config::plant_fields()) {
        INFO(fld.key);
        CHECK(fld.get(q) == fld.get(p));
    }
}

TEST_CASE("plant file: scenario plant_file < its plant: keys < --plant < --set") {
    const std::string pf = write_file("suspd-plant-order", "bench.yaml", "ms0: 41\ncs: 120\nkt: 200000\n");
    const std::string sc_file = write_file("suspd-plant-order", "s.yaml",
                                           "duration: 1\nplant_file: bench.yaml\nplant:\n  cs: 50\n  mass_amp: 0\n");
    config::Scenario sc = config::load_scenario(sc_file);
    CHECK(sc.plant.ms0 == 41.0);    // from the scenario's plant file (relative to the scenario)
    CHECK(sc.plant.cs == 50.0);     // the scenario's own plant: key wins over its plant file
    CHECK(sc.plant.kt == 200000.0);
    CHECK(sc.model.ms0 == 41.0);    // the design model follows the plant by default

    const std::string cli = write_file("suspd-plant-order", "cli.yaml", "cs: 77\nms0: 35\n");
    config::ScenarioOptions opt;
    opt.plant_file = cli;
    opt.sets = {{"plant.ms0", "36"}, {"model.ms0", "30"}};
    sc = config::load_scenario(sc_file, opt);
    CHECK(sc.plant.cs == 77.0);     // --plant over the scenario
    CHECK(sc.plant.ms0 == 36.0);    // --set over --plant
    CHECK(sc.model.ms0 == 30.0);    // the design model held at the nominal mass
    CHECK(sc.plant.kt == 200000.0);

    const std::string missing = write_file("suspd-plant-order", "m.yaml", "plant_file: nothere.yaml\n");
    CHECK_THAT(config_error_of([&] { config::load_scenario(missing); }), Catch::Contains("nothere.yaml"));
    // A plant file's values still meet the scenario's cross-field rules.
    const std::string light = write_file("suspd-plant-order", "light.yaml", "ms0: 10\n");
    config::ScenarioOptions lo;
    lo.plant_file = light;
    CHECK_THAT(config_error_of([&] { config::load_scenario("paper-bump", lo); }), Catch::Contains("mass_amp"));
}

TEST_CASE("scenario model: section: defaults from the plant, bounds enforced") {
    const config::Scenario sc = config::load_scenario("paper-bump");
    CHECK(sc.model.ms0 == sc.plant.ms0);
    CHECK(sc.model.kin == sc.plant.kin);
    config::ScenarioOptions opt;
    opt.sets = {{"model.kin", "-1"}};
    CHECK_THAT(config_error_of([&] { config::load_scenario("paper-bump", opt); }), Catch::Contains("model.kin"));
    opt.sets = {{"model.mass", "1"}};
    CHECK_THAT(config_error_of([&] { config::load_scenario("paper-bump", opt); }), Catch::Contains("unknown key"));
}

TEST_CASE("gains_file_text: a whole gain file that loads back to the same gains, bit for bit") {
    control::Gains g;
    g.lambda = 13.718281828459045;
    g.eta = 0.1 + 0.2;
    g.phi = 0.0123456789;
    g.v1 = 7.5;
    g.switching = control::SwitchingKind::Sign;
    g.adaptive.enabled = true;
    g.adaptive.kappa = 1e-5;
    const std::string text = config::gains_file_text(g, "tuned by a test");
    CHECK(text.rfind("# tuned by a test\n", 0) == 0);
    const std::string f = write_file("suspd-gains-text", "g.yaml", text);
    const control::Gains back = config::load_gains_file(f);
    for (const control::GainField& fld : control::gain_fields()) {
        INFO(fld.key);
        CHECK(fld.get(back) == fld.get(g));
    }
}

TEST_CASE("daemon config sim.plant_file: resolved beside the config, checked when the backend is sim") {
    write_file("suspd-plant-daemon", "p.yaml", "ms0: 38\n");
    const std::string cfg = write_file("suspd-plant-daemon", "d.yaml",
                                       "extends: " + suspd_test::source_dir() + "/config/sim.yaml\nsim:\n  plant_file: p.yaml\n");
    const config::DaemonConfig c = config::load_daemon_config(cfg);
    CHECK(c.sim.plant_file == (std::filesystem::temp_directory_path() / "suspd-plant-daemon" / "p.yaml").string());
    CHECK_THAT(c.text, Catch::Contains(c.sim.plant_file));  // a recording keeps the resolved path
    const std::string bad = write_file("suspd-plant-daemon", "bad.yaml",
                                       "extends: " + suspd_test::source_dir() + "/config/sim.yaml\nsim:\n  plant_file: none.yaml\n");
    CHECK_THAT(config_error_of([&] { config::load_daemon_config(bad); }), Catch::Contains("none.yaml"));
}
