// ServoRoad: the road plate's position loop, zr'' = wn^2 (r - zr) - 2 zeta wn zr', against its
// closed-form step responses (under-, critically and overdamped), superposition of steps,
// the steady state, zr_dot as the derivative of zr, and no allocation.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "no_alloc.hpp"
#include "suspd/sim/servo.hpp"

using namespace suspd::sim;

namespace {

constexpr double kPi = std::numbers::pi;

// The unit step response of wn^2 / (s^2 + 2 zeta wn s + wn^2) from rest, and its derivative
// (textbook forms, one per damping regime):
//   zeta < 1: 1 - e^{-zeta wn t} (cos wd t + zeta/sqrt(1 - zeta^2) sin wd t), wd = wn sqrt(1 - zeta^2);
//             derivative wn/sqrt(1 - zeta^2) e^{-zeta wn t} sin wd t
//   zeta = 1: 1 - e^{-wn t} (1 + wn t); derivative wn^2 t e^{-wn t}
//   zeta > 1: 1 + (p2 e^{p1 t} - p1 e^{p2 t}) / (p1 - p2), p1,2 = -wn (zeta -+ sqrt(zeta^2 - 1));
//             derivative p1 p2 (e^{p1 t} - e^{p2 t}) / (p1 - p2)
struct Step {
    double z, v;
};
Step unit_step(double wn, double zeta, double t) {
    if (t <= 0.0) return {0.0, 0.0};
    if (zeta < 1.0) {
        const double r = std::sqrt(1.0 - zeta * zeta), wd = wn * r, e = std::exp(-zeta * wn * t);
        return {1.0 - e * (std::cos(wd * t) + zeta / r * std::sin(wd * t)), wn / r * e * std::sin(wd * t)};
    }
    if (zeta == 1.0) {
        const double e = std::exp(-wn * t);
        return {1.0 - e * (1.0 + wn * t), wn * wn * t * e};
    }
    const double r = std::sqrt(zeta * zeta - 1.0), p1 = -wn * (zeta - r), p2 = -wn * (zeta + r);
    const double e1 = std::exp(p1 * t), e2 = std::exp(p2 * t);
    return {1.0 + (p2 * e1 - p1 * e2) / (p1 - p2), p1 * p2 * (e1 - e2) / (p1 - p2)};
}

// Largest |servo - analytic| over t in [0, 1] s (position, m; velocity, m/s) for a step of
// `r` at t = 0 from rest, on a grid that puts both the series (short tau) and the closed
// forms to work.
struct Worst {
    double z = 0.0, v = 0.0;
};
Worst step_error(const ServoParams& p, double r) {
    ServoRoad s(p);
    s.reset(0.0, 0.0);
    s.command(0.0, r);
    const double wn = 2.0 * kPi * p.bandwidth_hz;
    Worst w;
    for (int i = 0; i <= 20000; ++i) {
        const double t = i < 1000 ? 1e-6 * i : 5e-5 * (i - 1000) + 1e-3;  // 1 us steps first, then 50 us
        const Step a = unit_step(wn, p.damping, t);
        w.z = std::max(w.z, std::fabs(s.zr(t) - r * a.z));
        w.v = std::max(w.v, std::fabs(s.zr_dot(t) - r * a.v));
    }
    return w;
}

}  // namespace

TEST_CASE("servo: the step response is the second-order lag's closed form, under-, critically and overdamped",
          "[sim][servo]") {
    const double r = 0.01;  // m: the paper's Section 5 amplitude
    for (double zeta : {0.3, 0.7, 1.0, 2.0}) {
        const ServoParams p{10.0, zeta};
        const Worst w = step_error(p, r);
        INFO("zeta " << zeta << ": |dz| " << w.z << " m, |dv| " << w.v << " m/s");
        // Rounding only: 1e-14 of the step, and about 1e-14 of its peak speed (of the order of
        // wn r = 0.63 m/s).
        CHECK(w.z < 1e-16);
        CHECK(w.v < 1e-14);
    }
    // Just off critical damping on either side (|q tau| < 0.002 for the whole second): the
    // critical form, to within what the change in zeta itself moves (dz/dzeta is of the order
    // of the step, so about 1e-9 of it; the bound allows 100 times that).
    for (double zeta : {1.0 - 1e-9, 1.0 + 1e-9}) {
        ServoRoad s(ServoParams{10.0, zeta});
        s.reset();
        s.command(0.0, r);
        double worst = 0.0;
        for (int i = 0; i <= 1000; ++i) {
            const double t = 1e-3 * i;
            worst = std::max(worst, std::fabs(s.zr(t) - r * unit_step(2.0 * kPi * 10.0, 1.0, t).z));
        }
        INFO("zeta 1 " << (zeta < 1.0 ? "- " : "+ ") << "1e-9: " << worst << " m");
        CHECK(worst < 1e-7 * r);
    }
    // The hand numbers for zeta = 1, 10 Hz at t = 1/wn: 1 - 2/e = 0.26424 of the step.
    ServoRoad c(ServoParams{10.0, 1.0});
    c.reset();
    c.command(0.0, 1.0);
    CHECK(c.zr(1.0 / (20.0 * kPi)) == Approx(1.0 - 2.0 / std::exp(1.0)).epsilon(1e-12));
}

TEST_CASE("servo: commands chained at arbitrary times are one long evaluation, and steps superpose",
          "[sim][servo]") {
    for (double zeta : {0.7, 1.0, 2.0}) {
        const ServoParams p{8.0, zeta};
        const double wn = 2.0 * kPi * p.bandwidth_hz;
        // The same command re-written at irregular times changes nothing.
        ServoRoad once(p), chained(p);
        once.reset(0.0, 0.0);
        chained.reset(0.0, 0.0);
        once.command(0.0, 0.02);
        chained.command(0.0, 0.02);
        double t = 0.0, worst_same = 0.0;
        for (int k = 1; k <= 400; ++k) {
            t += 1e-4 * (1 + (k * 7919) % 37);  // 0.1 to 3.7 ms, irregular
            chained.command(t, 0.02);
            worst_same = std::max(worst_same, std::fabs(chained.zr(t + 3e-4) - once.zr(t + 3e-4)));
            worst_same = std::max(worst_same, std::fabs(chained.zr_dot(t + 3e-4) - once.zr_dot(t + 3e-4)) / wn);
        }
        INFO("zeta " << zeta << ": chained vs one evaluation " << worst_same);
        CHECK(worst_same < 1e-16);

        // Different commands at arbitrary times: the response is the sum of the step responses
        // (the system is linear): z(t) = sum_k (r_k - r_{k-1}) step(t - t_k).
        std::vector<double> tk, rk;
        ServoRoad s(p);
        s.reset(0.0, 0.0);
        double tc = 0.0, prev = 0.0;
        double worst_sum = 0.0;
        for (int k = 0; k < 60; ++k) {
            tc += 1e-3 * (1 + (k * 104729) % 23);         // 1 to 23 ms apart
            const double r = 0.01 * std::sin(0.7 * k + 0.3);  // m
            s.command(tc, r);
            tk.push_back(tc);
            rk.push_back(r - prev);
            prev = r;
            for (double dt : {0.0, 2e-4, 9e-4}) {
                const double te = tc + dt;
                double z = 0.0, v = 0.0;
                for (std::size_t j = 0; j < tk.size(); ++j) {
                    const Step a = unit_step(wn, zeta, te - tk[j]);
                    z += rk[j] * a.z;
                    v += rk[j] * a.v;
                }
                worst_sum = std::max(worst_sum, std::fabs(s.zr(te) - z));
                worst_sum = std::max(worst_sum, std::fabs(s.zr_dot(te) - v) / wn);
            }
        }
        INFO("zeta " << zeta << ": against superposed steps " << worst_sum);
        CHECK(worst_sum < 1e-15);
    }
}

TEST_CASE("servo: the position is continuous across a command, to the bit", "[sim][servo]") {
    ServoRoad s(ServoParams{10.0, 0.7}), old(ServoParams{10.0, 0.7});
    s.reset(0.0, 0.0);
    old.reset(0.0, 0.0);
    s.command(0.0, 0.01);
    old.command(0.0, 0.01);
    const double z = s.zr(0.0123), v = s.zr_dot(0.0123);
    s.command(0.0123, -0.03);
    CHECK(s.zr(0.0123) == z);  // what the plant caches at a step boundary is still right
    CHECK(s.zr_dot(0.0123) == v);
    CHECK(s.last_command() == -0.03);
    // ... and from there on the new command pulls it down against the old one's response.
    CHECK(s.zr_dot(0.0124) < old.zr_dot(0.0124));
    CHECK(s.zr(0.0130) < old.zr(0.0130));
}

TEST_CASE("servo: the steady state is the command, also after a very long hold", "[sim][servo]") {
    for (double zeta : {0.2, 0.7, 1.0, 2.0, 5.0}) {
        ServoRoad s(ServoParams{10.0, zeta});
        s.reset(0.5, 0.003);
        CHECK(s.zr(0.7) == 0.003);  // at rest, the command is where it stands
        CHECK(s.zr_dot(0.7) == 0.0);
        s.command(1.0, -0.025);
        // 20 s is at least 250 time constants 1/(zeta wn) (or, overdamped, of the slow pole).
        INFO("zeta " << zeta);
        CHECK(s.zr(21.0) == Approx(-0.025).margin(1e-15));
        CHECK(s.zr_dot(21.0) == Approx(0.0).margin(1e-15));
        // A hold of 1e5 s would overflow cosh(q tau) on its own: still finite, still the command.
        CHECK(s.zr(1.0e5) == Approx(-0.025).margin(1e-15));
        CHECK(std::isfinite(s.zr_dot(1.0e5)));
    }
}

TEST_CASE("servo: zr_dot is the derivative of zr", "[sim][servo]") {
    for (double zeta : {0.5, 1.0, 3.0}) {
        ServoRoad s(ServoParams{12.0, zeta});
        s.reset(0.0, 0.001);
        s.command(0.0, 0.02);
        s.command(0.031, -0.01);
        s.command(0.047, 0.005);
        double worst = 0.0, peak = 0.0;
        const double h = 1e-6;
        for (int i = 1; i < 400; ++i) {
            const double t = 0.047 + 2.5e-4 * i;
            const double fd = (s.zr(t + h) - s.zr(t - h)) / (2.0 * h);  // central difference, O(h^2)
            worst = std::max(worst, std::fabs(fd - s.zr_dot(t)));
            peak = std::max(peak, std::fabs(s.zr_dot(t)));
        }
        INFO("zeta " << zeta << ": worst " << worst << " m/s, peak speed " << peak << " m/s");
        REQUIRE(peak > 0.05);  // it moves
        CHECK(worst < 1e-7 * peak);
    }
}

TEST_CASE("servo: bad parameters are refused; a non-finite command or an earlier time changes nothing",
          "[sim][servo]") {
    CHECK_THROWS_AS(ServoRoad(ServoParams{0.0, 0.7}), std::invalid_argument);
    CHECK_THROWS_AS(ServoRoad(ServoParams{-1.0, 0.7}), std::invalid_argument);
    CHECK_THROWS_AS(ServoRoad(ServoParams{std::numeric_limits<double>::infinity(), 0.7}), std::invalid_argument);
    CHECK_THROWS_AS(ServoRoad(ServoParams{10.0, 0.0}), std::invalid_argument);
    CHECK_THROWS_AS(ServoRoad(ServoParams{10.0, std::numeric_limits<double>::quiet_NaN()}), std::invalid_argument);
    try {
        ServoRoad(ServoParams{10.0, -0.5});
        FAIL("negative damping accepted");
    } catch (const std::invalid_argument& e) {
        CHECK_THAT(e.what(), Catch::Matchers::Contains("damping"));
    }

    ServoRoad s(ServoParams{10.0, 0.7});
    ServoRoad ref(ServoParams{10.0, 0.7});
    s.reset();
    ref.reset();
    s.command(0.0, 0.01);
    ref.command(0.0, 0.01);
    s.command(0.02, std::numeric_limits<double>::quiet_NaN());  // holds 0.01
    CHECK(s.last_command() == 0.01);
    CHECK(s.zr(0.05) == Approx(ref.zr(0.05)).margin(1e-16));
    s.command(0.01, 0.01);  // before the last command's time: counts as t = 0.02
    CHECK(s.zr(0.05) == Approx(ref.zr(0.05)).margin(1e-16));
    CHECK(s.zr(0.0) == s.zr(0.02));  // before the segment: its start
}

TEST_CASE("servo: commanding and evaluating allocate nothing", "[sim][servo][no_alloc]") {
    ServoRoad s(ServoParams{10.0, 0.7});
    ServoRoad c(ServoParams{10.0, 1.0});
    ServoRoad o(ServoParams{10.0, 2.0});
    double sink = 0.0;
    suspd::test::NoAllocScope guard;
    for (int k = 0; k < 10000; ++k) {
        const double t = 1e-3 * k;
        for (ServoRoad* r : {&s, &c, &o}) {
            r->command(t, 0.01 * std::sin(3.0 * t));
            sink += r->zr(t + 5e-4) + r->zr_dot(t + 5e-4);
        }
    }
    CHECK(guard.allocations() == 0);
    CHECK(std::isfinite(sink));
}
