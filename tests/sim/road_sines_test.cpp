// A road's sinusoids (Road::sines(), Road::base()) and the plant advancing them by rotation:
// the same road as zr() evaluates, to rounding.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "suspd/sim/fast_sin.hpp"
#include "suspd/sim/plant.hpp"
#include "suspd/sim/road.hpp"

using namespace suspd::sim;

TEST_CASE("road: fast_cos agrees with std::cos", "[sim][road]") {
    double worst = 0.0;
    for (int i = -200000; i <= 200000; ++i) {
        const double x = i * 4.76837158203125e-3 + 0.123;  // |x| up to ~954, irregular
        worst = std::max(worst, std::fabs(fast_cos(x) - std::cos(x)));
    }
    for (int k = -1000; k <= 1000; ++k) {  // at and near the quadrant boundaries k pi/2
        for (double dx : {0.0, 1e-12, -1e-7, 0.785398, -0.785398}) {
            const double x = k * (std::numbers::pi / 2.0) + dx;
            worst = std::max(worst, std::fabs(fast_cos(x) - std::cos(x)));
        }
    }
    CHECK(worst <= 3e-16);
    CHECK(fast_cos(3.0e6) == std::cos(3.0e6));  // beyond 2^20: std::cos itself
    CHECK(std::isnan(fast_cos(std::numeric_limits<double>::quiet_NaN())));
}

TEST_CASE("road: base plus sines is zr, for the sine and the bump road", "[sim][road]") {
    const auto sine = make_sine_road({});
    const auto bump = make_bump_road({});
    const auto smooth_bump = make_bump_road({0.2, false});
    RoadSine s[4];
    REQUIRE(sine->sines(s, 4) == 1);
    CHECK(bump->sines(s, 0) == 2);  // the count, whatever fits
    CHECK(smooth_bump->sines(s, 4) == 0);
    for (const Road* r : {sine.get(), bump.get(), smooth_bump.get()}) {
        const std::size_t n = r->sines(s, 4);
        for (int i = 0; i <= 15000; ++i) {
            const double t = i * 1e-3;
            double z = 0.0;
            for (std::size_t k = 0; k < n; ++k) z += s[k].amplitude * fast_sin(s[k].omega * t + s[k].phase);
            REQUIRE(r->base(t) + z == Approx(r->zr(t)).margin(1e-17));
        }
    }
    // A road without sinusoids: base() is zr().
    const auto csv = make_sampled_road({0.0, 1.0}, {0.0, 0.01});
    CHECK(csv->sines(s, 4) == 0);
    CHECK(csv->base(0.5) == csv->zr(0.5));
}

TEST_CASE("plant: the road's sines by rotation stay on zr() over a whole scenario", "[sim][plant][road]") {
    // 15 s at 10 kHz: the rotated phases drift by rounding only between their exact anchors.
    const auto road = make_bump_road({});
    PlantParams p;
    Plant plant(p);
    double worst = 0.0;
    for (int i = 0; i < 150000; ++i) {
        REQUIRE(plant.step(p.u0 + 0.5 * std::sin(i * 1e-3), 1e-4, *road));
        worst = std::max(worst, std::fabs(plant.outputs().zr - road->zr(plant.time())));
    }
    // m, on a road of 0.02 m: rounding only (a few hundred ulps: the optimiser's level changes
    // the order of the sums), where a wrong rotation would be off by micrometres at once.
    INFO("worst " << worst);
    CHECK(worst < 1e-13);
}
