// The road servo's output stage: the stroke clamp and the held command, shared by the card
// and the simulated bench.
#include <catch2/catch.hpp>

#include <limits>

#include "no_alloc.hpp"
#include "suspd/drivers/road_stage.hpp"

using namespace suspd::drivers;

TEST_CASE("road stage: clamp to the stroke, hold on a non-finite command, volts from metres", "[road_stage]") {
    RoadServoChannel c;
    c.enabled = true;
    c.stroke_m = 0.03;
    c.volts_per_m = -120.0;
    c.offset_v = 0.5;
    RoadStage s(c);
    CHECK(s.last() == 0.0);  // the rest position until something is written
    CHECK(s.command(0.01) == 0.01);
    CHECK_FALSE(s.clamped());
    CHECK(s.command(0.05) == 0.03);
    CHECK(s.clamped());
    CHECK(s.command(-0.031) == -0.03);
    CHECK(s.clamped());
    CHECK(s.command(-0.03) == -0.03);
    CHECK_FALSE(s.clamped());
    s.written(0.02);
    CHECK(s.last() == 0.02);
    for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                       -std::numeric_limits<double>::infinity()}) {
        CHECK(s.command(bad) == 0.02);
        CHECK_FALSE(s.clamped());
    }
    // offset + scale * m: 0.5 V at rest, 0.5 - 120 * 0.02 = -1.9 V.
    CHECK(s.volts(0.0) == 0.5);
    CHECK(s.volts(0.02) == Approx(-1.9));

    // The default stage has no stroke: every command is the rest position.
    RoadStage none;
    CHECK(none.command(0.01) == 0.0);
}

TEST_CASE("road stage: command and written do not allocate", "[road_stage][rt]") {
    RoadServoChannel c;
    RoadStage s(c);
    double sink = 0.0;
    suspd::test::NoAllocScope guard;
    for (int k = 0; k < 1000; ++k) {
        const double z = s.command(1e-4 * (k % 500) - 0.025);
        s.written(z);
        sink += s.volts(z);
    }
    CHECK(guard.allocations() == 0);
    CHECK(sink != 0.0);
}
