// Passive: u = u0 (control/include/suspd/control/passive.hpp).
#include <catch2/catch.hpp>

#include <cmath>

#include "suspd/control/passive.hpp"

using namespace suspd::control;

TEST_CASE("control/passive: the valve stays at u0 whatever the state", "[control][passive]") {
    ValveRange v;
    v.u0 = 4.2;
    PassiveController c(v, Gains{});
    CHECK(c.kind() == ControllerKind::Passive);
    ControlInput in;
    in.x1 = 0.03;
    in.x2 = std::nan("");  // not used, so not a failure
    c.reset(in);
    const ControlOutput out = c.update(in);
    CHECK(out.ok);
    CHECK(out.u_cmd == 4.2);
    CHECK(out.u_raw == 4.2);
    CHECK_FALSE(out.saturated);
    CHECK(out.S == 0.0);
    CHECK(out.d1hat == 0.0);
    ValveRange bad;
    bad.u0 = 11.0;
    CHECK_THROWS_AS(PassiveController(bad, Gains{}), std::invalid_argument);
}
