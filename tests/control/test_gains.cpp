// check_gains (Eq. 31), valve/model checks, kind names, make_controller (control/src/gains.cpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <string>

#include "suspd/control/controller_factory.hpp"
#include "suspd/control/types.hpp"

using namespace suspd::control;

TEST_CASE("control/gains: the paper's gains pass, Eq. (31) violations are named", "[control][gains]") {
    CHECK(check_gains(Gains{}) == nullptr);  // lambda 10, eta 20, v = diag(2, 2)
    const double nan = std::nan("");
    struct Bad { const char* name; double Gains::*field; };
    for (const Bad b : {Bad{"lambda", &Gains::lambda}, Bad{"eta", &Gains::eta},
                        Bad{"v1", &Gains::v1}, Bad{"v2", &Gains::v2}}) {
        for (double value : {0.0, -1.0, nan, double(INFINITY)}) {
            Gains g;
            g.*b.field = value;
            const char* why = check_gains(g);
            INFO(b.name << " = " << value);
            REQUIRE(why != nullptr);
            CHECK(std::strncmp(why, b.name, std::strlen(b.name)) == 0);  // the message names it
        }
    }
    Gains g;
    g.lambda = -1.0;
    CHECK(std::string(check_gains(g)) == "lambda must be finite and > 0 (Eq. 31)");
}

TEST_CASE("control/gains: boundary layer, derivative filter and adaptive bounds", "[control][gains]") {
    Gains g;
    g.phi = 0.0;
    CHECK(check_gains(g) != nullptr);  // sat(S/0)
    g.switching = SwitchingKind::Sign;
    CHECK(check_gains(g) == nullptr);  // phi unused with sign
    g = Gains{};
    g.d1dot_tau = 0.0;
    CHECK(check_gains(g) == nullptr);  // no filter is allowed
    g.d1dot_tau = -1e-3;
    CHECK(check_gains(g) != nullptr);

    g = Gains{};
    g.adaptive.eta_min = -1.0;
    CHECK(check_gains(g) == nullptr);  // not enabled: not used
    g.adaptive.enabled = true;
    CHECK(check_gains(g) != nullptr);
    g.adaptive.eta_min = 30.0;
    g.adaptive.eta_max = 20.0;
    CHECK(check_gains(g) != nullptr);
    g.adaptive.eta_max = 30.0;
    CHECK(check_gains(g) == nullptr);
    g.adaptive.kappa = std::nan("");
    CHECK(check_gains(g) != nullptr);
}

TEST_CASE("control/gains: valve range and design model", "[control][gains]") {
    CHECK(check_valve_range(ValveRange{}) == nullptr);
    CHECK(check_valve_range(ValveRange{10.0, 0.0, 5.0}) != nullptr);
    CHECK(check_valve_range(ValveRange{0.0, 10.0, -1.0}) != nullptr);
    CHECK(check_design_model(DesignModel{}) == nullptr);
    DesignModel m;
    m.kin = 0.0;  // g = 0: the law divides by it
    CHECK(check_design_model(m) != nullptr);
    CHECK(DesignModel{}.g() == Approx(0.0047 * 6.0e4 / 30.0));  // 9.4 (m/s^2)/V
}

TEST_CASE("control/gains: controller kind names round-trip", "[control][gains]") {
    for (ControllerKind k : {ControllerKind::Passive, ControllerKind::Smc, ControllerKind::SmcNdob}) {
        ControllerKind back = ControllerKind::Passive;
        REQUIRE(parse_controller_kind(to_string(k), back));
        CHECK(back == k);
    }
    CHECK(std::string(to_string(ControllerKind::SmcNdob)) == "smc-ndob");
    ControllerKind out = ControllerKind::Smc;
    CHECK_FALSE(parse_controller_kind("SMC", out));
    CHECK_FALSE(parse_controller_kind(nullptr, out));
    CHECK(out == ControllerKind::Smc);
}

TEST_CASE("control/gains: make_controller builds each kind and refuses bad input", "[control][gains]") {
    for (ControllerKind k : {ControllerKind::Passive, ControllerKind::Smc, ControllerKind::SmcNdob}) {
        const auto c = make_controller(k, DesignModel{}, ValveRange{}, Gains{}, 1e-3);
        REQUIRE(c != nullptr);
        CHECK(c->kind() == k);
    }
    Gains g;
    g.eta = 0.0;
    CHECK_THROWS_AS(make_controller(ControllerKind::SmcNdob, DesignModel{}, ValveRange{}, g, 1e-3),
                    std::invalid_argument);
    CHECK_THROWS_AS(make_controller(ControllerKind::Smc, DesignModel{}, ValveRange{}, Gains{}, 0.0),
                    std::invalid_argument);
    // Live changes: a valid set takes effect, an invalid one is ignored.
    auto c = make_controller(ControllerKind::SmcNdob, DesignModel{}, ValveRange{}, Gains{}, 1e-3);
    Gains h;
    h.lambda = 12.0;
    c->set_gains(h);
    CHECK(c->gains().lambda == 12.0);
    h.lambda = -3.0;
    c->set_gains(h);
    CHECK(c->gains().lambda == 12.0);
}
