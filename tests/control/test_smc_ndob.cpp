// SMC-NDOB, Eqs. (26)-(30), closed on its own design model (tests/control/design_model_loop.hpp).
#include <catch2/catch.hpp>

#include <cmath>

#include "design_model_loop.hpp"
#include "suspd/control/smc_ndob.hpp"

using namespace suspd::control;
using suspd::test::DesignModelLoop;

TEST_CASE("control/smc_ndob: without disturbance S reaches the boundary layer and slides", "[control][smc_ndob]") {
    // Paper gains (lambda 10, eta 20, v 2), sat with phi = 0.1, Ts = 1 ms; d = 0 so the exact
    // d^ is 0 (the observer sees the exact model). With Eqs. (26)-(30),
    //   S' = lambda (d1 - d^1) + (d2 - d^2) - eta sw(S) = -eta sw(S).
    // x(0) = (0.02, 0): S(0) = lambda 0.02 = 0.2 = 2 phi. Reaching: S = 0.2 - 20 t until
    // S = phi at t_r = (0.2 - 0.1)/20 = 5 ms. In the layer, the command is held over a tick,
    // so S_{k+1} = S_k - Ts (eta/phi) S_k = 0.8 S_k. Once S ~ 0, e1' = -lambda e1: x1 ~ e^(-10 t).
    // u stays inside the valve: u(0) = 5 + (17.43 - 20)/9.4 = 4.73 V.
    DesignModelLoop loop;
    loop.x1 = 0.02;
    SmcNdobController c(loop.model, loop.valve, Gains{}, loop.Ts);
    c.reset(loop.input());
    double S_at_5ms = 0.0, S_at_10ms = 0.0, S_at_15ms = 0.0, x1_at_300 = 0.0;
    bool any_sat = false;
    for (int k = 0; k <= 500; ++k) {
        const double t = loop.t;
        const ControlOutput out = loop.tick(c);
        REQUIRE(out.ok);
        any_sat = any_sat || out.saturated;
        if (k == 0) {
            CHECK(out.S == Approx(0.2));
            CHECK(out.u_cmd == Approx(5.0 + (loop.model.ks / loop.model.ms0 * 0.02 - 20.0) / loop.model.g()));
        }
        if (k <= 5) CHECK(out.S == Approx(0.2 - 20.0 * t).margin(2e-3));  // reaching phase
        if (k >= 7) CHECK(std::fabs(out.S) <= 0.1);                       // inside the layer
        if (k == 5) S_at_5ms = out.S;
        if (k == 10) S_at_10ms = out.S;
        if (k == 15) S_at_15ms = out.S;
        if (k == 300) x1_at_300 = loop.x1;
    }
    CHECK_FALSE(any_sat);
    // Geometric decay 0.8 per tick in the layer (plus the slowly moving x1 behind it).
    CHECK(S_at_10ms / S_at_5ms == Approx(std::pow(0.8, 5)).epsilon(0.01));
    CHECK(S_at_15ms / S_at_10ms == Approx(std::pow(0.8, 5)).epsilon(0.1));
    // Sliding (S ~ 0): x1 ~ e^(-lambda t), so 0.2 s apart x1 falls by e^-2.
    CHECK(loop.x1 / x1_at_300 == Approx(std::exp(-10.0 * 0.2)).epsilon(0.01));
    CHECK(c.observer().state().d1hat == Approx(0.0).margin(1e-5));
}

TEST_CASE("control/smc_ndob: a constant d2 is learnt, S follows phi e2 / eta", "[control][smc_ndob]") {
    // d2 = 5 m/s^2, d1 = 0, x(0) = 0. The observer error e2 = d2 - d^2 = 5 e^(-v2 t).
    // In the layer, per tick: S_{k+1} = 0.8 S_k + Ts e2_k, whose forced solution is
    //   S_k = Ts 5 / (e^(-v2 Ts) - 0.8) e^(-v2 t_k) = 0.02525 e^(-2 t)
    // (the continuous S' = -(eta/phi) S + e2 gives 5/198 = 0.02525 too). Conventional SMC
    // would sit at S = phi d2 / eta = 0.025 for ever (test_smc.cpp).
    DesignModelLoop loop;
    loop.d2 = 5.0;
    SmcNdobController c(loop.model, loop.valve, Gains{}, loop.Ts);
    c.reset(loop.input());
    const double C = 1e-3 * 5.0 / (std::exp(-2e-3) - 0.8);
    for (int k = 0; k <= 3000; ++k) {
        const ControlOutput out = loop.tick(c);
        REQUIRE(out.ok);
        REQUIRE_FALSE(out.saturated);
        if (k == 500 || k == 1000 || k == 2000) {
            const double t = k * 1e-3;
            INFO("t = " << t);
            CHECK(out.S == Approx(C * std::exp(-2.0 * t)).epsilon(0.005));
            CHECK(out.d2hat == Approx(5.0 * (1 - std::exp(-2.0 * t))).epsilon(1e-4));
        }
    }
}

TEST_CASE("control/smc_ndob: saturation is flagged and clamped", "[control][smc_ndob]") {
    // At x = 0 right after reset, d^ = 0, d/dt d^1 = 0, S = 0, f(0) = 0, so
    //   u_raw = u0 + xd'' / g = 5 + 200 / 9.4 = 26.28 V -> clamped to 10 V.
    SmcNdobController c(DesignModel{}, ValveRange{}, Gains{}, 1e-3);
    ControlInput in;
    c.reset(in);
    in.ref.xd_ddot = 200.0;
    ControlOutput out = c.update(in);
    CHECK(out.ok);
    CHECK(out.saturated);
    CHECK(out.u_raw == Approx(5.0 + 200.0 / 9.4));
    CHECK(out.u_cmd == 10.0);
    // The observer is fed the APPLIED input (10 V), not u_raw. With x held at 0 over the next
    // period (w = 0, h = 0), Eq. (19) exactly: h2 = -(1 - e^(-v2 Ts)) g (u_applied - u0), and
    // d^2 = h2 = -(1 - e^-0.002) 9.4 5 = -0.09391 (26.28 V would give -0.4935).
    in.u_applied = out.u_cmd;
    out = c.update(in);
    CHECK(out.d2hat == Approx(-(1 - std::exp(-2.0 * 1e-3)) * 9.4 * 5.0).epsilon(1e-9));

    c.reset(ControlInput{});
    in = ControlInput{};
    in.ref.xd_ddot = -200.0;
    out = c.update(in);
    CHECK(out.saturated);
    CHECK(out.u_cmd == 0.0);
}

TEST_CASE("control/smc_ndob: a non-finite input is refused without touching the state", "[control][smc_ndob]") {
    // Twin controllers: b sees bad inputs in between; afterwards both must agree exactly.
    Gains g;
    g.adaptive.enabled = true;  // the adaptive gain is state too
    SmcNdobController a(DesignModel{}, ValveRange{}, g, 1e-3);
    SmcNdobController b(DesignModel{}, ValveRange{}, g, 1e-3);
    ControlInput in;
    in.x1 = 0.01;
    in.x2 = 0.1;
    a.reset(in);
    b.reset(in);
    in.x1 = 0.0102;
    REQUIRE(a.update(in).ok);
    REQUIRE(b.update(in).ok);

    ControlInput bad = in;
    bad.x1 = std::nan("");
    ControlOutput out = b.update(bad);
    CHECK_FALSE(out.ok);
    CHECK(out.u_cmd == 5.0);  // u0
    bad = in;
    bad.u_applied = INFINITY;
    CHECK_FALSE(b.update(bad).ok);
    bad = in;
    bad.ref.xd_ddot = -INFINITY;
    CHECK_FALSE(b.update(bad).ok);

    in.x1 = 0.0104;
    in.x2 = 0.09;
    in.u_applied = 6.0;
    const ControlOutput oa = a.update(in);
    const ControlOutput ob = b.update(in);
    REQUIRE(oa.ok);
    CHECK(ob.ok);
    CHECK(ob.u_cmd == oa.u_cmd);
    CHECK(ob.S == oa.S);
    CHECK(ob.d1hat == oa.d1hat);
    CHECK(ob.d2hat == oa.d2hat);
    CHECK(ob.eta == oa.eta);
}

TEST_CASE("control/smc_ndob: adaptive gain in the loop stays in its bounds", "[control][smc_ndob]") {
    Gains g;
    g.adaptive.enabled = true;
    DesignModelLoop loop;
    loop.x1 = 0.02;
    SmcNdobController c(loop.model, loop.valve, g, loop.Ts);
    c.reset(loop.input());
    CHECK(c.eta() == 20.0);  // starts at the fixed eta, clamped into [5, 60]
    double eta_max_seen = 0.0;
    for (int k = 0; k <= 2000; ++k) {
        const ControlOutput out = loop.tick(c);
        REQUIRE(out.ok);
        eta_max_seen = std::fmax(eta_max_seen, out.eta);
        CHECK(out.eta >= 5.0);
        CHECK(out.eta <= 60.0);
    }
    // With |S| -> 0 the leakage pulls eta down from where it started.
    CHECK(c.eta() < 20.0);
    CHECK(eta_max_seen > 20.0);  // it grew while |S| was large
}
