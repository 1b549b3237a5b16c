// The whole tick (read -> convert -> estimate -> control -> supervise -> write) and the
// plant step allocate nothing: a whole-heap hook, not only Eigen's.
#include <catch2/catch.hpp>

#include "no_alloc.hpp"
#include "suspd/config/scenario.hpp"
#include "suspd/config/sim_bench.hpp"
#include "suspd/control/metrics.hpp"
#include "suspd/offline/sim_run.hpp"
#include "suspd/realtime/pipeline.hpp"

using namespace suspd;

TEST_CASE("thousands of pipeline ticks on the simulated bench allocate nothing") {
    REQUIRE(test::hook_covers_malloc());
    config::ScenarioOptions o;
    o.sets = {{"sensors.level", "bench"}};
    const config::Scenario sc = config::load_scenario("paper-bump", o);
    drivers::SimDaq daq(config::sim_daq_config(sc, sc.control_rate_hz), config::make_road(sc.road));
    const auto map = config::sim_channel_map(sc);
    daq.open(map);
    daemon::PipelineSpec spec = daemon::pipeline_spec(sc, control::ControllerKind::SmcNdob);
    spec.zero = true;                            // zeroing runs too
    spec.supervisor = config::SupervisorLimits{};  // supervisor fully enabled: its checks run too
    daemon::Pipeline pipe(daq, map, spec);
    daemon::Tick& tick = pipe.tick();
    control::Controller* ctrl = pipe.controller(control::ControllerKind::SmcNdob);
    control::MetricsAccumulator metrics(sc.control_rate_hz, sc.plant.xR);

    // Warm up: zeroing, then arm (the estimator and controller start here, not under the hook).
    for (std::uint64_t k = 0; k < 600; ++k) tick.run(k, 0, 0);
    REQUIRE(tick.zeroed());
    REQUIRE(tick.arm(ctrl));

    test::NoAllocScope guard;
    for (std::uint64_t k = 600; k < 6600; ++k) {
        const daemon::TickRecord& r = tick.run(k, 0, 0);
        control::MetricsSample s;
        s.acc = r.acc;
        s.x1 = r.x_chassis;
        s.deflection = r.x_chassis - r.x_wheel;
        s.static_load = (sc.plant.ms0 + sc.plant.mu) * sc.plant.g;
        metrics.add(s);
    }
    const std::size_t allocs = guard.allocations();
    CHECK(allocs == 0);
    CHECK(tick.state() == daemon::LoopState::Armed);  // and it really controlled all along
    CHECK(metrics.samples() == 6000);
}
