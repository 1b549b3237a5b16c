// Each kind of configuration mistake gets one message naming file:line:col, the key
// and the allowed range (STYLE.md: compare the message text).
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "suspd/config/scenario.hpp"

using suspd::config::ConfigError;
using suspd::config::load_gains_file;
using suspd::config::load_scenario;
using suspd::config::ScenarioOptions;

namespace {
std::string write_tmp(const std::string& name, const std::string& text) {
    const auto dir = std::filesystem::temp_directory_path() / "suspd-config-tests";
    std::filesystem::create_directories(dir);
    const auto p = dir / name;
    std::ofstream(p) << text;
    return p.string();
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "(no error)";
}
}  // namespace

TEST_CASE("an unknown key names file:line:col and suggests the near miss") {
    const auto f = write_tmp("typo.yaml", "duration: 5\ngains:\n  lamda: 12\n");
    const std::string msg = error_of([&] { load_scenario(f); });
    // 'lamda' sits on line 3, column 3.
    CHECK_THAT(msg, Catch::Contains(f + ":3:3: gains.lamda: unknown key (did you mean 'lambda'?)"));
    CHECK_THAT(msg, Catch::Contains("allowed here: lambda, eta"));
}

TEST_CASE("a value out of range names the key and the allowed range") {
    const auto f = write_tmp("range.yaml", "gains:\n  lambda: -1\n");
    CHECK(error_of([&] { load_scenario(f); }) ==
          f + ":2:11: gains.lambda: -1 is out of range; allowed (0, 200] 1/s");
}

TEST_CASE("a negative mass is refused") {
    const auto f = write_tmp("mass.yaml", "plant:\n  ms0: -30\n");
    CHECK_THAT(error_of([&] { load_scenario(f); }), Catch::Contains(f + ":2:8: plant.ms0: -30 is out of range; allowed > 0 kg"));
}

TEST_CASE("a word where a number belongs") {
    const auto f = write_tmp("type.yaml", "duration: long\n");
    CHECK(error_of([&] { load_scenario(f); }) ==
          f + ":1:11: duration: 'long' is not a number; allowed > 0 s");
}

TEST_CASE("a choice outside its list names the allowed words") {
    const auto f = write_tmp("choice.yaml", "gains:\n  switching: tanh\n");
    CHECK(error_of([&] { load_scenario(f); }) ==
          f + ":2:14: gains.switching: 'tanh' is not allowed; allowed: sat, sign");
}

TEST_CASE("an unknown controller is refused with the list") {
    const auto f = write_tmp("ctl.yaml", "control:\n  controllers: [passive, lqr]\n");
    CHECK_THAT(error_of([&] { load_scenario(f); }),
               Catch::Contains("control.controllers: 'lqr' is not a controller; allowed: passive, smc, smc-ndob"));
}

TEST_CASE("a YAML syntax error carries its position") {
    const auto f = write_tmp("syntax.yaml", "gains:\n  lambda: [1, 2\n");
    CHECK_THAT(error_of([&] { load_scenario(f); }), Catch::StartsWith(f + ":") && Catch::Contains("YAML syntax error"));
}

TEST_CASE("an unknown scenario lists the known ones") {
    const std::string msg = error_of([] { load_scenario("no-such-road"); });
    CHECK_THAT(msg, Catch::Contains("unknown scenario 'no-such-road'") && Catch::Contains("paper-bump") &&
                        Catch::Contains("paper-sin"));
}

TEST_CASE("command-line overrides are validated like the file, and say so") {
    ScenarioOptions o;
    o.sets = {{"gains.eta", "0"}};
    CHECK(error_of([&] { load_scenario("paper-bump", o); }) ==
          "(--set) gains.eta: 0 is out of range; allowed (0, 200] m/s^2");
    o.sets = {{"gains.etaa", "3"}};
    CHECK_THAT(error_of([&] { load_scenario("paper-bump", o); }),
               Catch::Contains("(--set) gains.etaa: unknown key (did you mean 'eta'?)"));
    CHECK_THROWS_AS(suspd::config::parse_override("lambda"), ConfigError);
}

TEST_CASE("a gains file's errors name the gains file") {
    const auto g = write_tmp("bad-gains.yaml", "lambda: 10\nv1: 0\n");
    ScenarioOptions o;
    o.gains_file = g;
    CHECK(error_of([&] { load_scenario("paper-bump", o); }) == g + ":2:5: gains.v1: 0 is out of range; allowed (0, 1000] 1/s");
    CHECK(error_of([&] { load_gains_file(g); }) == g + ":2:5: v1: 0 is out of range; allowed (0, 1000] 1/s");
}

TEST_CASE("a missing file says so") {
    CHECK(error_of([] { load_gains_file("/nonexistent/gains.yaml"); }) == "/nonexistent/gains.yaml: cannot open file");
}
