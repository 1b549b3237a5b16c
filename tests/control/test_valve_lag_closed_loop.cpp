// The regulator-lag extension (docs/valve-lag.md) on the simulated bench: the paper's bump
// road with a lagging regulator (plant.tau_v), the whole per-tick pipeline.
#include <catch2/catch.hpp>

#include <string>

#include "no_alloc.hpp"
#include "suspd/config/scenario.hpp"
#include "suspd/config/sim_bench.hpp"
#include "suspd/control/metrics.hpp"
#include "suspd/offline/sim_run.hpp"
#include "suspd/realtime/pipeline.hpp"

using namespace suspd;
using control::ControllerKind;

namespace {
struct Pair {
    control::Metrics passive, ndob;
};
// paper-bump (15 s, 1 kHz control, 10 kHz plant, ideal sensors) with the regulator lag
// tau_v in the plant and valve_tau in the gains.
Pair bump(const std::string& tau_v, const std::string& valve_tau,
          std::vector<config::Override> extra = {}) {
    config::ScenarioOptions o;
    o.sets = {{"plant.tau_v", tau_v}, {"gains.valve_tau", valve_tau}, {"control.controllers", "passive,smc-ndob"}};
    o.sets.insert(o.sets.end(), extra.begin(), extra.end());
    const config::Scenario sc = config::load_scenario("paper-bump", o);
    const auto p = daemon::run_scenario(sc, ControllerKind::Passive, nullptr);
    const auto n = daemon::run_scenario(sc, ControllerKind::SmcNdob, nullptr);
    REQUIRE_FALSE(p.plant_failed);
    REQUIRE_FALSE(n.plant_failed);
    return {p.metrics, n.metrics};
}
}  // namespace

TEST_CASE("control/valve_lag closed loop: the paper's law fails the target with a 50 ms regulator",
          "[control][valve_lag][closed_loop]") {
    // The measurement: 0.390 of passive, peak RTF 1.65 (the tyre leaves the road).
    const Pair m = bump("0.05", "0");
    CHECK((m.ndob.rms_acc_w / m.passive.rms_acc_w > 0.15 || m.ndob.peak_rtf >= 0.8));
}

TEST_CASE("control/valve_lag closed loop: with valve_tau = tau_v SMC-NDOB meets the target",
          "[control][valve_lag][closed_loop]") {
    // Requirement: rms_acc_w <= 0.15 of passive and peak RTF < 0.8 for tau_v up to 0.1 s.
    for (const char* tau : {"0.005", "0.02", "0.05", "0.1"}) {
        INFO("tau_v = valve_tau = " << tau << " s");
        const Pair m = bump(tau, tau);
        CHECK(m.ndob.rms_acc_w / m.passive.rms_acc_w <= 0.15);
        CHECK(m.ndob.peak_rtf < 0.8);
        CHECK(m.ndob.peak_rsd < 1.0);
        CHECK(m.ndob.liftoff_frac == 0.0);
        // the weighting hides chatter (MODEL.md §5): the unweighted figures must agree
        CHECK(m.ndob.rms_acc < 0.2 * m.passive.rms_acc);
        CHECK(m.ndob.peak_acc < m.passive.peak_acc);
    }
}

TEST_CASE("control/valve_lag closed loop: valve_tau = 0 gives the paper's figures exactly",
          "[control][valve_lag][closed_loop]") {
    // The new gains at non-default values are inert while valve_tau = 0.
    const Pair a = bump("0.02", "0");
    const Pair b = bump("0.02", "0", {{"gains.valve_k", "7"}, {"gains.valve_filter_tau", "0.03"}});
    CHECK(a.ndob.rms_acc_w == b.ndob.rms_acc_w);
    CHECK(a.ndob.peak_rtf == b.ndob.peak_rtf);
    CHECK(a.ndob.peak_acc == b.ndob.peak_acc);
}

TEST_CASE("control/valve_lag closed loop: pipeline ticks with the stage on allocate nothing",
          "[control][valve_lag][no_alloc]") {
    REQUIRE(test::hook_covers_malloc());
    config::ScenarioOptions o;
    o.sets = {{"sensors.level", "bench"}, {"plant.tau_v", "0.05"}, {"gains.valve_tau", "0.05"}};
    const config::Scenario sc = config::load_scenario("paper-bump", o);
    REQUIRE(sc.gains.valve_tau == 0.05);
    drivers::SimDaq daq(config::sim_daq_config(sc, sc.control_rate_hz), config::make_road(sc.road));
    const auto map = config::sim_channel_map(sc);
    daq.open(map);
    daemon::PipelineSpec spec = daemon::pipeline_spec(sc, ControllerKind::SmcNdob);
    spec.zero = true;
    spec.supervisor = config::SupervisorLimits{};
    daemon::Pipeline pipe(daq, map, spec);
    daemon::Tick& tick = pipe.tick();
    control::Controller* ctrl = pipe.controller(ControllerKind::SmcNdob);
    for (std::uint64_t k = 0; k < 600; ++k) tick.run(k, 0, 0);
    REQUIRE(tick.zeroed());
    REQUIRE(tick.arm(ctrl));
    control::Gains retuned = sc.gains;
    retuned.valve_tau = 0.07;  // within the armed 2x step

    test::NoAllocScope guard;
    for (std::uint64_t k = 600; k < 6600; ++k) {
        if (k == 3000) pipe.set_gains(retuned);  // the live path, under the hook
        tick.run(k, 0, 0);
    }
    const std::size_t allocs = guard.allocations();
    CHECK(allocs == 0);
    CHECK(tick.state() == daemon::LoopState::Armed);
    CHECK(ctrl->gains().valve_tau == 0.07);
}
