// The shipped scenario and gain files load, and say what the paper says.
#include <catch2/catch.hpp>

#include "suspd/config/scenario.hpp"

using namespace suspd;

TEST_CASE("every shipped scenario loads") {
    const auto names = config::scenario_names();
    REQUIRE(names.size() >= 3);
    for (const auto& n : names) {
        INFO(n);
        CHECK_NOTHROW(config::load_scenario(n));
    }
}

TEST_CASE("paper-bump restates Section 4.1 and MODEL.md §3") {
    const config::Scenario sc = config::load_scenario("paper-bump");
    CHECK(sc.road.type == "bump");
    CHECK(sc.road.bump.scale == Approx(0.2));
    CHECK(sc.duration == Approx(15.0));
    CHECK(sc.control_rate_hz == Approx(1000.0));
    CHECK(sc.plant_rate_hz == Approx(10000.0));
    CHECK(sc.gains.lambda == Approx(10.0));
    CHECK(sc.gains.eta == Approx(20.0));
    CHECK(sc.gains.v1 == Approx(2.0));
    CHECK(sc.gains.switching == control::SwitchingKind::Sat);
    CHECK(sc.plant.mass_amp == Approx(16.6));
    CHECK(sc.controllers.size() == 3);
}

TEST_CASE("overrides apply in order: scenario, then gains file, then --set") {
    config::ScenarioOptions o;
    o.gains_file = std::string(SUSPD_SOURCE_DIR) + "/config/gains/paper-literal.yaml";
    o.sets = {{"gains.eta", "15"}, {"control.rate", "100"}};
    const config::Scenario sc = config::load_scenario("paper-sin", o);
    CHECK(sc.gains.switching == control::SwitchingKind::Sign);
    CHECK(sc.gains.eta == Approx(15.0));
    CHECK(sc.control_rate_hz == Approx(100.0));
}
