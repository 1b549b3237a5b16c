// The quarter-car plant (MODEL.md §2) against closed forms and MODEL.md §7.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "suspd/sim/plant.hpp"
#include "suspd/sim/regulator.hpp"
#include "suspd/sim/road.hpp"

using namespace suspd::sim;

namespace {

constexpr double kH = 1e-4;  // the default 10 kHz plant step

std::unique_ptr<Road> flat_road() { return make_sampled_road({0.0}, {0.0}); }

// No air spring (D = r = 0 makes Ae = 0, so ka = 0), constant mass, no d1: a linear 2-DOF.
PlantParams linear_params() {
    PlantParams p;
    p.air.D = 0.0;
    p.air.r = 0.0;
    p.mass_amp = 0.0;
    p.d1_amp = 0.0;
    return p;
}

// Free vibration of M x'' + K x = 0, M = diag(ms, mu), K = [[ks, -ks], [-ks, ks + kt]], from
// x(0) = (x10, 0), x'(0) = 0. det(K - lambda M) = 0:
//   ms mu lambda^2 - (ks mu + (ks + kt) ms) lambda + ks kt = 0,  lambda = w^2;
// mode i has shape (1, r_i) with r_i = (ks - lambda_i ms)/ks, and x = sum_i c_i (1, r_i) cos(w_i t)
// with c1 + c2 = x10, c1 r1 + c2 r2 = 0.
struct TwoDof {
    double w1, w2, r1, r2, c1, c2;
    TwoDof(double ms, double mu, double ks, double kt, double x10) {
        const double a = ms * mu, b = -(ks * mu + (ks + kt) * ms), c = ks * kt;
        const double disc = std::sqrt(b * b - 4.0 * a * c);
        const double l1 = (-b - disc) / (2.0 * a), l2 = (-b + disc) / (2.0 * a);
        w1 = std::sqrt(l1);
        w2 = std::sqrt(l2);
        r1 = (ks - l1 * ms) / ks;
        r2 = (ks - l2 * ms) / ks;
        c1 = x10 * r2 / (r2 - r1);
        c2 = x10 - c1;
    }
    double x1(double t) const { return c1 * std::cos(w1 * t) + c2 * std::cos(w2 * t); }
    double x3(double t) const { return c1 * r1 * std::cos(w1 * t) + c2 * r2 * std::cos(w2 * t); }
};

// x1 error at T of the linear 2-DOF from x1(0) = 1 mm, stepping n times.
double two_dof_error(double T, int n) {
    const PlantParams p = linear_params();
    Plant plant(p);
    PlantState s0;
    s0.x1 = 1e-3;
    s0.uv = p.u0;
    plant.reset(s0);
    const auto road = flat_road();
    for (int i = 0; i < n; ++i) plant.step(p.u0, T / n, *road);
    const TwoDof ref(p.ms0, p.mu, p.ks, p.kt, 1e-3);
    return std::fabs(plant.state().x1 - ref.x1(plant.time()));
}

class NanAfterRoad final : public Road {
public:
    explicit NanAfterRoad(double t_nan) : t_nan_(t_nan) {}
    double zr(double t) const noexcept override {
        return t > t_nan_ ? std::numeric_limits<double>::quiet_NaN() : 0.0;
    }

private:
    double t_nan_;
};

}  // namespace

TEST_CASE("plant: static equilibrium stays exactly at rest", "[sim][plant]") {
    PlantParams p;
    p.d1_amp = 0.0;
    p.mass_amp = 0.0;
    Plant plant(p);
    const auto road = flat_road();
    for (int i = 0; i < 10000; ++i) REQUIRE(plant.step(p.u0, kH, *road));
    // a = 0, uv = u0: Fs = (ks + ka) 0 = 0, Fu = Aas kin (u0 - u0) = 0, Ft = min(kt 0, .) = 0,
    // so every derivative is exactly zero.
    const PlantState& s = plant.state();
    CHECK(s.x1 == 0.0);
    CHECK(s.x2 == 0.0);
    CHECK(s.x3 == 0.0);
    CHECK(s.x4 == 0.0);
    CHECK(s.uv == p.u0);
    const PlantOutputs& o = plant.outputs();
    CHECK(o.acc == 0.0);
    CHECK(o.Fs == 0.0);
    CHECK(o.Fu == 0.0);
    CHECK(o.Ft == 0.0);
    CHECK_FALSE(o.liftoff);
    // ka(0, kin u0) = ka(0, 3 bar) = 39.5 kN/m (MODEL.md §2); (30 + 5.5) 9.81 = 348.255 N.
    CHECK(o.ka == Approx(39.5e3).margin(50.0));
    CHECK(o.static_load == Approx(348.255).epsilon(1e-12));
    CHECK(o.Ft_max == Approx(348.255).epsilon(1e-12));
    CHECK(plant.time() == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("plant: linear 2-DOF free vibration matches the modal solution, error ~h^4", "[sim][plant][rk4]") {
    const PlantParams p = linear_params();
    const TwoDof ref(p.ms0, p.mu, p.ks, p.kt, 1e-3);
    // 165 lambda^2 - 6627970 lambda + 4.9666e9 = 0: lambda = 763.87 and 39405.6 (1/s^2), so
    // w1 = 27.638 rad/s (body, 4.40 Hz) and w2 = 198.51 rad/s (wheel hop, 31.59 Hz).
    CHECK(ref.w1 == Approx(27.638).epsilon(1e-4));
    CHECK(ref.w2 == Approx(198.51).epsilon(1e-4));
    Plant plant(p);
    PlantState s0;
    s0.x1 = 1e-3;
    s0.uv = p.u0;
    plant.reset(s0);
    const auto road = flat_road();
    double worst = 0.0;
    for (int i = 0; i < 10000; ++i) {
        REQUIRE(plant.step(p.u0, kH, *road));
        const double t = plant.time();
        worst = std::max({worst, std::fabs(plant.state().x1 - ref.x1(t)), std::fabs(plant.state().x3 - ref.x3(t))});
        REQUIRE_FALSE(plant.outputs().liftoff);  // |kt x3| stays far below 348 N
    }
    // RK4 phase error per step (w h)^5/120 at w2 h = 0.0198: 2.5e-11 rad, times 1e4 steps times
    // the wheel mode's ~1e-4 m amplitude: ~3e-11 m.
    CHECK(worst < 1e-9);
    // Convergence order: h = 1/400 and 1/800 over 0.5 s (w2 h = 0.5 and 0.25): ratio ~2^4.
    const double e1 = two_dof_error(0.5, 200), e2 = two_dof_error(0.5, 400), e3 = two_dof_error(0.5, 800);
    CHECK(e1 / e2 == Approx(16.0).epsilon(0.2));
    CHECK(e2 / e3 == Approx(16.0).epsilon(0.1));
}

TEST_CASE("plant: d1 is added to x1' (Eq. 12)", "[sim][plant]") {
    // With no spring at all (ks = 0, no air spring) the chassis feels no force: x2 = 0 and
    // x1' = d1 = A sin(2 pi f t), so x1(t) = A/(2 pi f) (1 - cos 2 pi f t).
    PlantParams p = linear_params();
    p.ks = 0.0;
    p.d1_amp = 0.015;
    p.d1_freq = 0.5;
    p.mass_amp = 16.6;  // inertia only: irrelevant without forces
    Plant plant(p);
    const auto road = flat_road();
    for (int i = 0; i < 13000; ++i) REQUIRE(plant.step(p.u0, kH, *road));
    const double t = plant.time();
    const double w = 2.0 * std::numbers::pi * 0.5;
    CHECK(plant.state().x2 == 0.0);
    CHECK(plant.state().x1 == Approx(0.015 / w * (1.0 - std::cos(w * t))).margin(1e-12));
    CHECK(plant.outputs().d1 == Approx(0.015 * std::sin(w * t)).margin(1e-14));
    // ms(t) = 30 + 16.6 sin(t) (Section 4.1).
    CHECK(plant.outputs().ms == Approx(30.0 + 16.6 * std::sin(t)).epsilon(1e-13));
    CHECK(plant.outputs().static_load == Approx((30.0 + 16.6 * std::sin(t) + 5.5) * 9.81).epsilon(1e-13));
}

TEST_CASE("plant: passive on the sine road (MODEL.md §7)", "[sim][plant][scenario]") {
    const PlantParams p;  // Table 1, ms(t) = 30 + 16.6 sin t, d1 = 0.015 sin(pi t)
    Plant plant(p);
    const auto road = make_sine_road({});  // Eq. (47): 0.02 sin(pi t)
    double peak_x1 = 0.0, peak_rsd = 0.0;
    for (int i = 0; i < 150000; ++i) {
        REQUIRE(plant.step(p.u0, kH, *road));
        const PlantState& s = plant.state();
        peak_x1 = std::max(peak_x1, std::fabs(s.x1));
        peak_rsd = std::max(peak_rsd, std::fabs(s.x1 - s.x3) / p.xR);
        REQUIRE_FALSE(plant.outputs().liftoff);
    }
    // 0.5 Hz is far below the body mode (~6 Hz with ka = 39.5 kN/m): the chassis follows the
    // road, 0.02 m, plus d1's integral and the undamped ringing (MODEL.md §7: 0.020..0.025 m;
    // Table 2: 0.0237). The deflection carries the inertia force, ~ms w^2 zr / (ks + ka) ~ 1e-4 m,
    // plus ringing (MODEL.md §7: RSD < 0.1; Table 2: 0.0787).
    CHECK(peak_x1 >= 0.020);
    CHECK(peak_x1 <= 0.025);
    CHECK(peak_rsd < 0.1);
}

TEST_CASE("plant: a road dropping away clips the tire force at the static load", "[sim][plant]") {
    PlantParams p;
    p.d1_amp = 0.0;
    p.mass_amp = 0.0;
    Plant plant(p);
    // Flat for 10 ms, then 0.1 m down in 1 ms (100 m/s, i.e. ~5000 g: no wheel follows that).
    const auto road = make_sampled_road({0.0, 0.010, 0.011}, {0.0, 0.0, -0.1});
    for (int i = 0; i < 100; ++i) REQUIRE(plant.step(p.u0, kH, *road));
    CHECK_FALSE(plant.outputs().liftoff);
    CHECK(plant.outputs().Ft == 0.0);
    for (int i = 0; i < 20; ++i) REQUIRE(plant.step(p.u0, kH, *road));  // t = 12 ms
    const PlantOutputs& o = plant.outputs();
    // kt (zu - zr) ~ 190000 * 0.1 = 19 kN > (30 + 5.5) 9.81 = 348.255 N: clipped, Eq. (5).
    CHECK(o.liftoff);
    CHECK(o.Ft == Approx(348.255).epsilon(1e-12));
    CHECK(o.Ft == o.Ft_max);
    // The tire lets go once kt (zu - zr) reaches 348 N, 1.8 mm into the drop (t = 10.018 ms);
    // from there the wheel falls at (Fs - 348.255)/mu with Fs still small: x4 ~ -63.3 m/s^2 * 1.98 ms.
    CHECK(plant.state().x4 == Approx(-348.255 / 5.5 * (0.012 - 0.010018)).epsilon(0.03));
}

TEST_CASE("plant: valve clamping and the actuator force (Eqs. 8-9)", "[sim][plant]") {
    PlantParams p;
    p.d1_amp = 0.0;
    p.mass_amp = 0.0;
    Plant plant(p);
    const auto road = flat_road();
    REQUIRE(plant.step(100.0, kH, *road));
    // Clamped to u_max = 10 V: Fu = Aas kin (10 - 5) = 0.0047 * 6e4 * 5 = 1410 N;
    // ka at P = kin 10 V = 6 bar: 6e5 * 0.116754 + 4498.7 = 74551 N/m.
    CHECK(plant.state().uv == 10.0);
    CHECK(plant.outputs().Fu == Approx(1410.0).epsilon(1e-12));
    CHECK(plant.outputs().ka == Approx(74551.0).epsilon(1e-4));
    // Eq. (1) at the end of the step: acc = (-Fs + Fu)/ms.
    const PlantOutputs& o = plant.outputs();
    CHECK(o.acc == Approx((-o.Fs + o.Fu) / 30.0).epsilon(1e-14));
    REQUIRE(plant.step(-3.0, kH, *road));
    CHECK(plant.state().uv == 0.0);
    CHECK(plant.outputs().Fu == Approx(-1410.0).epsilon(1e-12));
}

TEST_CASE("plant: regulator lag and slew limit", "[sim][plant]") {
    SECTION("closed forms of regulator_voltage") {
        // Lag only: uv = u - (u - uv0) e^{-t/tau}.
        CHECK(regulator_voltage(5.0, 7.0, 0.05, 0.0, 0.1) == Approx(7.0 - 2.0 * std::exp(-2.0)).epsilon(1e-15));
        // Slew only, 10 V/s: a ramp, then held at the command.
        CHECK(regulator_voltage(5.0, 7.0, 0.0, 10.0, 0.1) == Approx(6.0).epsilon(1e-15));
        CHECK(regulator_voltage(5.0, 7.0, 0.0, 10.0, 0.5) == 7.0);
        CHECK(regulator_voltage(5.0, 3.0, 0.0, 10.0, 0.1) == Approx(4.0).epsilon(1e-15));
        // Both: |u - uv|/tau = 40 V/s > 10 V/s until |u - uv| = slew tau = 0.5 V, at
        // t1 = (2 - 0.5)/10 = 0.15 s; then uv = u - 0.5 e^{-(t - t1)/tau}.
        CHECK(regulator_voltage(5.0, 7.0, 0.05, 10.0, 0.1) == Approx(6.0).epsilon(1e-15));
        CHECK(regulator_voltage(5.0, 7.0, 0.05, 10.0, 0.25) == Approx(7.0 - 0.5 * std::exp(-2.0)).epsilon(1e-15));
        // Neither: the command at once.
        CHECK(regulator_voltage(5.0, 7.0, 0.0, 0.0, 1e-4) == 7.0);
    }
    SECTION("stepped inside the plant") {
        PlantParams p;
        p.tau_v = 0.05;
        p.slew_v_per_s = 10.0;
        Plant plant(p);
        const auto road = flat_road();
        // The flow is autonomous, so 2500 exact steps compose to the exact 0.25 s value.
        for (int i = 0; i < 2500; ++i) REQUIRE(plant.step(7.0, kH, *road));
        CHECK(plant.state().uv == Approx(7.0 - 0.5 * std::exp(-2.0)).epsilon(1e-12));
        CHECK(plant.outputs().Fu == Approx(0.0047 * 6e4 * (2.0 - 0.5 * std::exp(-2.0))).epsilon(1e-12));
    }
}

TEST_CASE("plant: mass_weight adds the weight change, the lift-off bound stays (ms0 + mu) g", "[sim][plant]") {
    PlantParams p;
    p.mass_weight = true;
    p.d1_amp = 0.0;
    Plant plant(p);
    const auto road = flat_road();
    REQUIRE(plant.step(p.u0, 0.5, *road));  // one long step: t = 0.5 s
    const PlantOutputs& o = plant.outputs();
    const double ms = 30.0 + 16.6 * std::sin(0.5);
    CHECK(o.ms == Approx(ms).epsilon(1e-14));
    CHECK(o.static_load == Approx((ms + 5.5) * 9.81).epsilon(1e-14));
    CHECK(o.Ft_max == Approx(348.255).epsilon(1e-14));
    // Eq. (1) with the weight: ms x2' = -Fs + Fu - (ms - ms0) g.
    CHECK(o.acc == Approx((-o.Fs + o.Fu - (ms - 30.0) * 9.81) / ms).epsilon(1e-12));
}

TEST_CASE("plant: a non-finite state or input is refused, nothing is committed", "[sim][plant]") {
    const PlantParams p;
    Plant plant(p);
    const NanAfterRoad road(0.0105);
    int i = 0;
    while (plant.step(p.u0, kH, road)) {
        REQUIRE(plant.nonfinite_state() == nullptr);
        REQUIRE(++i < 200);
    }
    const PlantState before = plant.state();
    const double t_before = plant.time();
    const char* name = plant.nonfinite_state();
    REQUIRE(name != nullptr);
    const std::string n(name);
    CHECK((n == "x1" || n == "x2" || n == "x3" || n == "x4"));
    CHECK(t_before == Approx(0.0105).margin(1.5e-4));
    CHECK(std::memcmp(&before, &plant.state(), sizeof(PlantState)) == 0);
    CHECK(std::isfinite(plant.outputs().acc));

    const auto flat = flat_road();
    CHECK_FALSE(plant.step(p.u0, 0.0, *flat));
    CHECK(std::string(plant.nonfinite_state()) == "h");
    CHECK_FALSE(plant.step(p.u0, std::numeric_limits<double>::infinity(), *flat));
    CHECK_FALSE(plant.step(std::numeric_limits<double>::quiet_NaN(), kH, *flat));
    CHECK(std::string(plant.nonfinite_state()) == "u");
    CHECK(plant.time() == t_before);
    CHECK(plant.step(p.u0, kH, *flat));
    CHECK(plant.nonfinite_state() == nullptr);

    PlantState bad;
    bad.x3 = std::numeric_limits<double>::infinity();
    plant.reset(bad);
    CHECK(std::string(plant.nonfinite_state()) == "x3");
    CHECK(plant.state().x3 == 0.0);
    CHECK(plant.time() == 0.0);
}

TEST_CASE("plant: bit-identical runs for identical inputs", "[sim][plant]") {
    const PlantParams p;
    auto run = [&p](Plant& plant, const Road& road, int n) {
        for (int i = 0; i < n; ++i) {
            const double u = 5.0 + 3.0 * std::sin(0.01 * i) + ((i / 37) % 2 == 0 ? 0.5 : -0.5);
            REQUIRE(plant.step(u, kH, road));
        }
    };
    const auto road_a = make_bump_road({});
    const auto road_b = make_bump_road({});
    Plant a(p), b(p);
    // Interleaved, each on its own road object, so no state leaks between them.
    for (int k = 0; k < 30; ++k) {
        run(a, *road_a, 500);
        run(b, *road_b, 500);
    }
    CHECK(std::memcmp(&a.state(), &b.state(), sizeof(PlantState)) == 0);
    CHECK(std::memcmp(&a.outputs().acc, &b.outputs().acc, sizeof(double)) == 0);
    CHECK(a.state().x1 != 0.0);
    // And again after reset: the same bytes as a fresh plant.
    a.reset();
    Plant c(p);
    run(a, *road_a, 3000);
    run(c, *road_b, 3000);
    CHECK(std::memcmp(&a.state(), &c.state(), sizeof(PlantState)) == 0);
}

TEST_CASE("plant: nonsense parameters are rejected by name", "[sim][plant]") {
    PlantParams p;
    p.mass_amp = 31.0;
    CHECK_THROWS_WITH(Plant(p), Catch::Matchers::Contains("mass_amp"));
    p = PlantParams{};
    p.u0 = 11.0;
    CHECK_THROWS_WITH(Plant(p), Catch::Matchers::Contains("u0"));
    p = PlantParams{};
    p.kt = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(Plant(p), Catch::Matchers::Contains("kt"));
}
