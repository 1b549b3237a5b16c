// The paper's comparison (Section 4.2) through the whole per-tick pipeline, with the
// expectations of MODEL.md §7 and the issue. Ratios and rankings, not the paper's
// absolute numbers (those are not reachable from its stated model, MODEL.md §7).
#include <catch2/catch.hpp>

#include "suspd/config/scenario.hpp"
#include "suspd/offline/sim_run.hpp"

using namespace suspd;
using control::ControllerKind;

namespace {
struct Three {
    control::Metrics passive, smc, ndob;
};
Three run3(const std::string& scenario, const config::ScenarioOptions& opt = {}) {
    const config::Scenario sc = config::load_scenario(scenario, opt);
    const auto rs = daemon::run_all(sc, "");
    REQUIRE(rs.size() == 3);
    for (const auto& r : rs) REQUIRE_FALSE(r.plant_failed);
    return {rs[0].metrics, rs[1].metrics, rs[2].metrics};
}
}  // namespace

TEST_CASE("passive on the sine road: MODEL.md §7's recognisable result") {
    config::ScenarioOptions o;
    o.sets = {{"control.controllers", "passive"}};
    const config::Scenario sc = config::load_scenario("paper-sin", o);
    const auto r = daemon::run_scenario(sc, ControllerKind::Passive, nullptr);
    // Undamped passive bench on 0.02 sin(pi t): the chassis follows the road with a
    // small resonant overshoot (its 4.8 Hz mode is far above 0.5 Hz).
    CHECK(r.metrics.peak_x1 >= 0.020);
    CHECK(r.metrics.peak_x1 <= 0.025);
    CHECK(r.metrics.peak_rsd < 0.1);
}

TEST_CASE("paper-bump, boundary layer at 1 kHz: SMC-NDOB beats passive and SMC") {
    const Three m = run3("paper-bump");
    CHECK(m.ndob.rms_acc_w < 0.5 * m.passive.rms_acc_w);
    CHECK(m.ndob.rms_acc_w <= 1.1 * m.smc.rms_acc_w);
    CHECK(m.ndob.peak_x1 <= 0.8 * m.passive.peak_x1);  // at least 20 % below passive
    for (const auto* x : {&m.passive, &m.smc, &m.ndob}) {
        CHECK(x->peak_rsd < 1.0);
        CHECK(x->peak_rtf < 1.0);
    }
    // MODEL.md §7: passive has the smallest RSD (active control spends stroke on comfort).
    CHECK(m.passive.peak_rsd < m.smc.peak_rsd);
    CHECK(m.passive.peak_rsd < m.ndob.peak_rsd);
    // The weighting hides chatter: the unweighted figures must agree.
    CHECK(m.ndob.rms_acc < 0.5 * m.passive.rms_acc);
    CHECK(m.ndob.peak_acc < m.passive.peak_acc);
}

TEST_CASE("paper-sin, boundary layer at 1 kHz: SMC-NDOB below passive, within 10 % of SMC") {
    const Three m = run3("paper-sin");
    CHECK(m.ndob.rms_acc_w < m.passive.rms_acc_w);
    CHECK(m.ndob.rms_acc_w <= 1.1 * m.smc.rms_acc_w);
    for (const auto* x : {&m.passive, &m.smc, &m.ndob}) {
        CHECK(x->peak_rsd < 1.0);
        CHECK(x->peak_rtf < 1.0);
    }
}

TEST_CASE("the literal law (sign switching, 100 Hz) chatters and rides worse than passive") {
    // MODEL.md §4: sign(S) with eta = 20 at a 0.01 s tick drives the valve +-2.1 V
    // each tick, exciting the 34 Hz wheel-hop mode: RMS acceleration several times passive.
    config::ScenarioOptions o;
    o.gains_file = std::string(SUSPD_SOURCE_DIR) + "/config/gains/paper-literal.yaml";
    o.sets = {{"control.rate", "100"}};
    const Three m = run3("paper-bump", o);
    CHECK(m.ndob.rms_acc > 3.0 * m.passive.rms_acc);
    CHECK(m.smc.rms_acc > 3.0 * m.passive.rms_acc);
    // and it is reproducible: the same run twice gives the same figures
    const Three again = run3("paper-bump", o);
    CHECK(again.ndob.rms_acc == m.ndob.rms_acc);
}

TEST_CASE("the realistic bench sensors cost little against ideal ones on the bump") {
    config::ScenarioOptions o;
    o.sets = {{"sensors.level", "bench"}, {"control.controllers", "smc-ndob"}};
    const config::Scenario bench = config::load_scenario("paper-bump", o);
    const auto rb = daemon::run_scenario(bench, ControllerKind::SmcNdob, nullptr);
    const config::Scenario ideal = config::load_scenario("paper-bump");
    const auto ri = daemon::run_scenario(ideal, ControllerKind::SmcNdob, nullptr);
    // Encoder 0.01 mm, 0.01 m/s^2 noise, 0.5 Hz AC coupling (MODEL.md §5): within 15 %.
    CHECK(rb.metrics.rms_acc_w < 1.15 * ri.metrics.rms_acc_w);
    CHECK(rb.metrics.rms_acc < 1.15 * ri.metrics.rms_acc);
}
