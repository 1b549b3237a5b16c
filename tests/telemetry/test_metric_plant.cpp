// The plant the metrics are normalised by, one answer for the report and the telemetry:
// the scenario's on the sim backend, the config's design model and rattle space (with
// Table 1's tyre) elsewhere.
#include <catch2/catch.hpp>

#include "suspd/config/daemon_config.hpp"
#include "suspd/config/metric_plant.hpp"
#include "suspd/config/scenario.hpp"
#include "suspd/sim/plant.hpp"

using suspd::config::metric_plant;

TEST_CASE("metric_plant: the scenario's plant on the sim backend, the design model elsewhere", "[telemetry][plant]") {
    const auto cfg = suspd::config::load_daemon_config(std::string(SUSPD_SOURCE_DIR) + "/config/sim.yaml",
                                                       {{"supervisor.rattle_space", "0.03"}, {"model.ms0", "31"}});
    const suspd::sim::PlantParams table1{};
    SECTION("sim: the scenario's") {
        const auto sc = suspd::config::load_scenario(cfg.sim.scenario);
        const auto p = metric_plant(cfg, "sim");
        CHECK(p.xR == sc.plant.xR);
        CHECK(p.kt == sc.plant.kt);
        CHECK(p.ms == sc.plant.ms0);
        CHECK(p.mu == sc.plant.mu);
        CHECK(p.source == "the plant of scenario " + sc.name + ", which the sim backend ran");
        CHECK(p.warning.empty());
        CHECK(p.load() == Approx((sc.plant.ms0 + sc.plant.mu) * sc.plant.g));
    }
    SECTION("another backend: the rattle space and the design model's ms0, Table 1's tyre") {
        for (const char* backend : {"comedi", "replay"}) {
            const auto p = metric_plant(cfg, backend);
            CHECK(p.xR == 0.03);
            CHECK(p.ms == 31.0);
            CHECK(p.kt == table1.kt);
            CHECK(p.mu == table1.mu);
            CHECK(p.source == "ms0 of the config's design model; kt and mu of Table 1, which no daemon config key holds");
        }
    }
    SECTION("no backend named: the config's (sim here)") {
        CHECK(metric_plant(cfg, "").source.rfind("the plant of scenario", 0) == 0);
    }
    SECTION("defaults standing in for a config that did not load: never the scenario") {
        const auto p = metric_plant(suspd::config::DaemonConfig{}, "sim", false);
        CHECK(p.source.rfind("ms0 of the default design model", 0) == 0);
    }
    SECTION("a scenario that does not load: the fallback, said so") {
        auto broken = cfg;
        broken.sim.scenario = "/nonexistent/scenario.yaml";
        const auto p = metric_plant(broken, "sim");
        CHECK(p.xR == 0.03);
        CHECK(p.warning.rfind("scenario /nonexistent/scenario.yaml does not load here (", 0) == 0);
    }
}
