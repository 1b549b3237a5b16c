// The gains schema comes from the one gain table: bounds, overrides, text.
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

#include "suspd/config/daemon_config.hpp"
#include "suspd/config/gains_text.hpp"
#include "suspd/config/scenario.hpp"
#include "suspd/control/gain_table.hpp"
#include "test_util.hpp"

using namespace suspd;
using suspd_test::config_error_of;
using suspd_test::source_dir;
using suspd_test::write_file;

TEST_CASE("config/gains: the safety review's gains are refused, naming the range") {
    const control::Gains base;
    CHECK(config_error_of([&] { config::apply_gain_overrides(base, {{"eta", "1e6"}}); }) ==
          "(request) eta: 1e+06 is out of range; allowed (0, 200] m/s^2");
    CHECK(config_error_of([&] { config::apply_gain_overrides(base, {{"lambda", "1e4"}}); }) ==
          "(request) lambda: 10000 is out of range; allowed (0, 200] 1/s");
    const auto f = write_file("suspd-gains-schema", "hot.yaml", "lambda: 10\neta: 1e6\n");
    CHECK(config_error_of([&] { config::load_gains_file(f); }) ==
          f + ":2:6: eta: 1e+06 is out of range; allowed (0, 200] m/s^2");
    CHECK(config_error_of([&] { config::apply_gain_overrides(base, {{"adaptive.kappa", "2e4"}}); }) ==
          "(request) adaptive.kappa: 20000 is out of range; allowed [0, 10000] 1/s^2");
    CHECK(config_error_of([&] { config::apply_gain_overrides(base, {{"d1dot_tau", "-0.1"}}); }) ==
          "(request) d1dot_tau: -0.1 is out of range; allowed [0, 1] s");
    // The upper ends themselves are legal.
    const auto g = config::apply_gain_overrides(base, {{"lambda", "200"}, {"eta", "200"}, {"phi", "10"}});
    CHECK(g.lambda == 200.0);
    CHECK(g.eta == 200.0);
}

TEST_CASE("config/gains: cross-field rules and choice names keep their texts") {
    const control::Gains base;
    CHECK(config_error_of([&] { config::apply_gain_overrides(base, {{"switching", "bang"}}); }) ==
          "(request) switching: 'bang' is not allowed; allowed: sat, sign");
    CHECK(config_error_of([&] {
              config::apply_gain_overrides(base, {{"adaptive.eta_min", "30"}, {"adaptive.eta_max", "20"}});
          }) == "(request) adaptive.eta_max: must be >= eta_min (30.000000)");
    CHECK_THAT(config_error_of([&] { config::apply_gain_overrides(base, {{"adaptive.kapa", "3"}}); }),
               Catch::Contains("adaptive.kapa: unknown key (did you mean 'kappa'?)"));
}

TEST_CASE("config/gains: every field of the table can be set by request, and only it changes") {
    for (const control::GainField& f : control::gain_fields()) {
        INFO(f.key);
        const control::Gains base;
        std::string value;
        double expect = 0.0;
        if (f.type == control::GainType::Number) {
            expect = f.hi;  // the upper bound: legal, and far from every default
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.17g", expect);
            value = buf;
        } else if (f.type == control::GainType::Flag) {
            expect = 1.0 - f.get(base);
            value = expect != 0.0 ? "true" : "false";
        } else {
            expect = 1.0 - f.get(base);
            value = f.choices[static_cast<int>(expect)];
        }
        // adaptive.eta_min at its top needs eta_max up there too.
        std::vector<config::Override> sets{{f.key, value}};
        if (std::string(f.key) == "adaptive.eta_min") sets.push_back({"adaptive.eta_max", "200"});
        const control::Gains g = config::apply_gain_overrides(base, sets);
        CHECK(f.get(g) == expect);
        for (const control::GainField& other : control::gain_fields())
            if (&other != &f && !(sets.size() > 1 && std::string(other.key) == "adaptive.eta_max"))
                CHECK(other.get(g) == other.get(base));
    }
}

TEST_CASE("config/gains: requests round-trip the gains in force bit for bit") {
    control::Gains base;
    base.lambda = 0.1 + 0.2;  // not representable in few digits
    base.adaptive.kappa = 1.0 / 3.0;
    base.switching = control::SwitchingKind::Sign;
    const control::Gains g = config::apply_gain_overrides(base, {});
    for (const control::GainField& f : control::gain_fields()) {
        INFO(f.key);
        CHECK(f.get(g) == f.get(base));
    }
}

TEST_CASE("config/gains: gains_summary names every field from the table") {
    CHECK(config::gains_summary(control::Gains{}) ==
          "lambda=10 eta=20 v1=2 v2=2 switching=sat phi=0.1 d1dot_tau=0.01 adaptive.enabled=false "
          "adaptive.kappa=50 adaptive.leakage=0.5 adaptive.eta_min=5 adaptive.eta_max=60 valve_tau=0 "
          "valve_k=20 valve_filter_tau=0.01");
    control::Gains g;
    g.switching = control::SwitchingKind::Sign;
    g.adaptive.enabled = true;
    g.lambda = 12.5;
    const std::string s = config::gains_summary(g);
    CHECK_THAT(s, Catch::StartsWith("lambda=12.5 eta=20 ") && Catch::Contains(" switching=sign ") &&
                      Catch::Contains(" adaptive.enabled=true "));
}

TEST_CASE("config/gains: every shipped gains file and config is inside the new bounds") {
    for (const char* f : {"/config/gains/paper.yaml", "/config/gains/paper-literal.yaml"}) {
        INFO(f);
        const control::Gains g = config::load_gains_file(source_dir() + f);
        CHECK(control::first_out_of_bounds(g) == nullptr);
    }
    for (const auto& n : config::scenario_names()) {
        INFO(n);
        CHECK(control::first_out_of_bounds(config::load_scenario(n).gains) == nullptr);
    }
    // The VM test's reference scenario (tests/vm) too.
    CHECK(control::first_out_of_bounds(config::load_scenario(source_dir() + "/tests/vm/vm-paper-bump.yaml").gains) ==
          nullptr);
    for (const char* f : {"/config/bench.yaml", "/config/sim.yaml", "/config/vm-comedi-test.yaml"}) {
        INFO(f);
        CHECK(control::first_out_of_bounds(config::load_daemon_config(source_dir() + f).gains) == nullptr);
    }
}
