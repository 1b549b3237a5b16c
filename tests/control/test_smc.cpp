// Conventional SMC, the paper's comparison (control/include/suspd/control/smc.hpp).
#include <catch2/catch.hpp>

#include <cmath>

#include "design_model_loop.hpp"
#include "suspd/control/smc.hpp"

using namespace suspd::control;
using suspd::test::DesignModelLoop;

TEST_CASE("control/smc: S = lambda e1 + e2 reaches the layer, a constant d2 leaves phi d2/eta", "[control][smc]") {
    // S' = lambda d1 + d2 - eta sw(S). d = 0, x(0) = (0.02, 0): S(0) = 0.2, reaching at
    // S' = -20, so S(5 ms) = 0.1 = phi, and inside the layer it decays.
    // With d2 = 5 the layer's equilibrium is S = phi d2 / eta = 0.1 * 5 / 20 = 0.025
    // (per tick: S = 0.8 S + Ts d2 -> S = 0.001 * 5 / 0.2 = 0.025, the same).
    DesignModelLoop loop;
    loop.x1 = 0.02;
    SmcController c(loop.model, loop.valve, Gains{}, loop.Ts);
    c.reset(loop.input());
    for (int k = 0; k <= 100; ++k) {
        const double t = loop.t;
        const ControlOutput out = loop.tick(c);
        REQUIRE(out.ok);
        CHECK(out.d1hat == 0.0);  // no observer
        CHECK(out.d2hat == 0.0);
        if (k <= 5) CHECK(out.S == Approx(0.2 - 20.0 * t).margin(2e-3));
        if (k >= 7) CHECK(std::fabs(out.S) <= 0.1);
        if (k == 100) CHECK(std::fabs(out.S) < 1e-3);
    }

    DesignModelLoop dl;
    dl.d2 = 5.0;
    SmcController c2(dl.model, dl.valve, Gains{}, dl.Ts);
    c2.reset(dl.input());
    ControlOutput out;
    for (int k = 0; k <= 2000; ++k) out = dl.tick(c2);
    CHECK(out.S == Approx(0.1 * 5.0 / 20.0).epsilon(0.01));
}

TEST_CASE("control/smc: one tick by hand, saturation, non-finite input", "[control][smc]") {
    // x = (0.01, 0.1), xd = 0: S = 10 * 0.01 + 0.1 = 0.2 > phi, so sat = 1 and
    // u = (-10 * 0.1 + 871.33 * 0.01 - 20) / 9.4 = (-1 + 8.7133 - 20) / 9.4 = -1.3071 V.
    SmcController c(DesignModel{}, ValveRange{}, Gains{}, 1e-3);
    ControlInput in;
    in.x1 = 0.01;
    in.x2 = 0.1;
    const ControlOutput out = c.update(in);
    CHECK(out.S == Approx(0.2));
    CHECK(out.u_raw == Approx(5.0 + (-1.0 + 26140.0 / 30.0 * 0.01 - 20.0) / 9.4));
    CHECK_FALSE(out.saturated);
    CHECK(out.eta == 20.0);

    in.ref.xd_ddot = 100.0;  // + 100/9.4 = 10.6 V: 14.33 V raw
    const ControlOutput sat = c.update(in);
    CHECK(sat.saturated);
    CHECK(sat.u_cmd == 10.0);

    in.x2 = std::nan("");
    const ControlOutput bad = c.update(in);
    CHECK_FALSE(bad.ok);
    CHECK(bad.u_cmd == 5.0);
}
