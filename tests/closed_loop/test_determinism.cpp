// Bit-identical results for the same inputs and seed (issue: determinism).
#include <catch2/catch.hpp>
#include <sstream>

#include "suspd/config/scenario.hpp"
#include "suspd/offline/sim_run.hpp"

using namespace suspd;

TEST_CASE("two runs of a noisy scenario give identical traces, byte for byte") {
    config::ScenarioOptions o;
    o.sets = {{"sensors.level", "bench"}, {"duration", "3"}};
    const config::Scenario sc = config::load_scenario("paper-bump", o);
    std::ostringstream a, b;
    const auto ra = daemon::run_scenario(sc, control::ControllerKind::SmcNdob, &a);
    const auto rb = daemon::run_scenario(sc, control::ControllerKind::SmcNdob, &b);
    REQUIRE(ra.ticks == 3000);
    CHECK(a.str().size() > 100000);
    CHECK(a.str() == b.str());
    CHECK(ra.metrics.rms_acc_w == rb.metrics.rms_acc_w);  // exact, not approximate
}

TEST_CASE("another seed changes the noise, and so the trace") {
    config::ScenarioOptions o;
    o.sets = {{"sensors.level", "bench"}, {"duration", "1"}};
    const config::Scenario s1 = config::load_scenario("paper-bump", o);
    o.sets.push_back({"sensors.seed", "99"});
    const config::Scenario s2 = config::load_scenario("paper-bump", o);
    std::ostringstream a, b;
    daemon::run_scenario(s1, control::ControllerKind::SmcNdob, &a);
    daemon::run_scenario(s2, control::ControllerKind::SmcNdob, &b);
    CHECK(a.str() != b.str());
}

TEST_CASE("running the controllers side by side changes no result") {
    const config::Scenario sc = config::load_scenario("paper-sin");
    const auto all = daemon::run_all(sc, "");
    const auto alone = daemon::run_scenario(sc, control::ControllerKind::Smc, nullptr);
    CHECK(all[1].metrics.rms_acc_w == alone.metrics.rms_acc_w);
    CHECK(all[1].metrics.peak_x1 == alone.metrics.peak_x1);
}
