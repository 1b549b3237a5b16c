// The road shaper: whatever it is asked, the command stays inside the stroke, the velocity
// and the acceleration limits at every tick, and a rest request ends exactly at rest.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "no_alloc.hpp"
#include "suspd/realtime/road_shaper.hpp"

using suspd::daemon::RoadShaper;

namespace {

suspd::drivers::RoadServoChannel servo() {
    suspd::drivers::RoadServoChannel s;
    s.enabled = true;
    s.stroke_m = 0.04;
    s.max_velocity = 0.2;
    s.max_acceleration = 3.0;
    return s;
}

// Checks every tick's command against the limits; returns the commands.
std::vector<double> drive(RoadShaper& r, const std::vector<double>& targets) {
    std::vector<double> out;
    double p_prev = r.position(), v_prev = r.velocity();
    const double dt = r.dt();
    for (double t : targets) {
        const double p = r.step(t);
        const double v = (p - p_prev) / dt;
        INFO("tick " << out.size() << " target " << t << " command " << p << " velocity " << v);
        REQUIRE(std::isfinite(p));
        REQUIRE(std::fabs(p) <= r.stroke());
        REQUIRE(std::fabs(v) <= r.max_velocity() * (1 + 1e-9));
        REQUIRE(std::fabs(v - v_prev) <= r.max_acceleration() * dt * (1 + 1e-6) + 1e-12);
        p_prev = p;
        v_prev = v;
        out.push_back(p);
    }
    return out;
}

}  // namespace

TEST_CASE("road shaper: steps, NaN, targets beyond the stroke and random jumps never break a limit") {
    RoadShaper r(servo(), 1000.0);
    std::vector<double> t;
    for (int i = 0; i < 500; ++i) t.push_back(0.03);  // a step
    for (int i = 0; i < 500; ++i) t.push_back(1.0);   // far beyond the stroke
    for (int i = 0; i < 300; ++i) t.push_back(-1.0);  // a full reversal
    for (int i = 0; i < 50; ++i) t.push_back(std::numeric_limits<double>::quiet_NaN());  // counts as rest
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    for (int i = 0; i < 3000; ++i) t.push_back(u(rng));  // a new random target every tick
    for (int i = 0; i < 200; ++i) t.push_back(std::sin(2 * M_PI * 40.0 * i / 1000.0) * 0.04);  // 40 Hz: far too fast
    drive(r, t);
}

TEST_CASE("road shaper: a target beyond the stroke ends at the stroke, not past it") {
    RoadShaper r(servo(), 1000.0);
    const std::vector<double> p = drive(r, std::vector<double>(2000, 0.5));
    REQUIRE_THAT(p.back(), Catch::Matchers::WithinAbs(0.04, 1e-4));
}

TEST_CASE("road shaper: a profile within the limits is followed closely") {
    RoadShaper r(servo(), 1000.0);
    // The paper's experiment sine, 0.01 m at 0.5 Hz, blended in over 2 s (as the sequencer does).
    std::vector<double> t;
    for (int k = 0; k < 20000; ++k) {
        const double w = k < 2000 ? 0.5 - 0.5 * std::cos(M_PI * k / 2000.0) : 1.0;
        t.push_back(w * 0.01 * std::sin(M_PI * k / 1000.0));
    }
    const std::vector<double> p = drive(r, t);
    double worst = 0.0;
    for (std::size_t k = 0; k < t.size(); ++k) worst = std::max(worst, std::fabs(p[k] - t[k]));
    INFO("largest tracking error " << worst << " m");
    REQUIRE(worst < 1e-6);
}

TEST_CASE("road shaper: asked for rest from anywhere, it stands exactly at rest within home_ticks") {
    for (double start : {0.04, -0.04, 0.013}) {
        RoadShaper r(servo(), 1000.0);
        drive(r, std::vector<double>(2000, start));
        // Leave at full speed towards the far end, then ask for rest.
        drive(r, std::vector<double>(20, -start));
        const long n = r.home_ticks();
        std::vector<double> rest(static_cast<std::size_t>(n), 0.0);
        const std::vector<double> p = drive(r, rest);
        INFO("from " << start);
        REQUIRE(r.at_rest());
        REQUIRE(p.back() == 0.0);
        // Smoothly: no overshoot of rest beyond a rounding step.
        const double sign = p[p.size() / 2] >= 0 ? 1.0 : -1.0;
        for (std::size_t k = p.size() / 2; k < p.size(); ++k) REQUIRE(sign * p[k] >= -1e-9);
    }
}

TEST_CASE("road shaper: a step is approached without overshooting by more than one acceleration step") {
    RoadShaper r(servo(), 1000.0);
    const std::vector<double> p = drive(r, std::vector<double>(1000, 0.02));
    const double step = r.max_acceleration() * r.dt() * r.dt();
    for (double x : p) REQUIRE(x <= 0.02 + step);
    REQUIRE_THAT(p.back(), Catch::Matchers::WithinAbs(0.02, 1e-12));
}

TEST_CASE("road shaper: step() allocates nothing") {
    RoadShaper r(servo(), 1000.0);
    suspd::test::NoAllocScope count;
    double sum = 0;
    for (int k = 0; k < 10000; ++k) sum += r.step(0.01 * std::sin(k * 0.001));
    REQUIRE(count.allocations() == 0);
    REQUIRE(std::isfinite(sum));
}

TEST_CASE("road shaper: nonsense limits are refused") {
    auto s = servo();
    s.max_velocity = 0.0;
    REQUIRE_THROWS_AS(RoadShaper(s, 1000.0), std::invalid_argument);
    s = servo();
    s.stroke_m = std::numeric_limits<double>::quiet_NaN();
    REQUIRE_THROWS_AS(RoadShaper(s, 1000.0), std::invalid_argument);
    REQUIRE_THROWS_AS(RoadShaper(servo(), 0.0), std::invalid_argument);
}

TEST_CASE("road shaper: a target that jumps toward the stroke's end after a reversal stays inside the limits") {
    // Found by a fuzzer: the braking law's distance is exact only for whole numbers of
    // acceleration steps, and a jump fed forward as a velocity pushed the plate onto the
    // stroke's braking curve; the hard clamp then broke the acceleration limit by 12 %.
    RoadShaper r(servo(), 1000.0);
    std::vector<double> t;
    auto add = [&](int n, double v) { t.insert(t.end(), static_cast<std::size_t>(n), v); };
    add(46, std::numeric_limits<double>::quiet_NaN());
    add(46, 0.0);
    add(64, -0.01695);
    add(139, -0.04454);
    add(54, 0.01693);
    add(10, -0.04);
    add(500, -0.04);
    drive(r, t);
    // And many random jumps between the stroke's ends at a coarse rate too.
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-0.06, 0.06);
    std::uniform_int_distribution<int> len(1, 200);
    for (double rate : {1000.0, 200.0}) {
        RoadShaper q(servo(), rate);
        std::vector<double> jumps;
        while (jumps.size() < 200000) {
            const double v = u(rng);
            jumps.insert(jumps.end(), static_cast<std::size_t>(len(rng)), v);
        }
        drive(q, jumps);
    }
}

TEST_CASE("road shaper: hold() stands the plate where the card left it") {
    RoadShaper r(servo(), 1000.0);
    drive(r, std::vector<double>(100, 0.03));
    r.hold(0.001);
    REQUIRE(r.position() == 0.001);
    REQUIRE(r.velocity() == 0.0);
    drive(r, std::vector<double>(3000, 0.0));
    REQUIRE(r.at_rest());
}
