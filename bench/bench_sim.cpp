// One plant step (RK4 at 10 kHz), one whole pipeline tick on the simulated bench, and
// the whole paper-bump scenario through run_scenario (the work `suspd sim` does).
// Run: build/bench/suspd_bench_sim   (not a test: it measures wall-clock time)
#define CATCH_CONFIG_MAIN
#define CATCH_CONFIG_ENABLE_BENCHMARKING
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "suspd/config/scenario.hpp"
#include "suspd/offline/sim_run.hpp"
#include "suspd/sim/plant.hpp"
#include "suspd/sim/road.hpp"

using namespace suspd;

namespace {
// Median over batches, so a busy neighbour's time slice lands in a tail, not the figure.
template <class F>
double median_ns(F&& f, int batches, int per_batch) {
    std::vector<double> v;
    for (int b = 0; b < batches; ++b) {
        const auto t0 = std::chrono::steady_clock::now();
        for (int i = 0; i < per_batch; ++i) f();
        v.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / per_batch);
    }
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}
}  // namespace

TEST_CASE("plant step") {
    const config::Scenario sc = config::load_scenario("paper-bump");
    sim::Plant plant(sc.plant);
    const auto road = config::make_road(sc.road);
    double u = 5.0;
    auto step = [&] {
        plant.step(u, 1e-4, *road);
        u = plant.time() > 15.0 ? (plant.reset(), 5.0) : 5.0 + 0.5 * plant.state().x1;
    };
    std::printf("plant step: median %.1f ns\n", median_ns(step, 101, 10000));
    BENCHMARK("plant step (RK4, 1e-4 s)") { step(); return plant.state().x1; };
}

TEST_CASE("paper-bump scenario, smc-ndob") {
    const config::Scenario sc = config::load_scenario("paper-bump");
    std::vector<double> wall;
    for (int i = 0; i < 15; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        const auto r = daemon::run_scenario(sc, control::ControllerKind::SmcNdob, nullptr);
        wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        REQUIRE(r.ticks == 15000);
    }
    std::sort(wall.begin(), wall.end());
    std::printf("paper-bump smc-ndob (15 s at 1 kHz, plant 10 kHz): median %.2f ms, min %.2f ms = %.0fx real time\n",
                wall[wall.size() / 2], wall.front(), 15000.0 / wall[wall.size() / 2]);
    std::printf("  per pipeline tick (10 plant substeps + read, convert, estimate, control, write): %.0f ns\n",
                wall[wall.size() / 2] * 1e6 / 15000.0);
}
