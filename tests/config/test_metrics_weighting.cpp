// `metrics.weighting` in a scenario (default paper-eq46) and in a daemon config (default
// iso2631-wk): the three words, and file:line:col errors naming the allowed ones.
#include <catch2/catch.hpp>

#include <string>

#include "suspd/config/daemon_config.hpp"
#include "suspd/config/scenario.hpp"
#include "test_util.hpp"

using namespace suspd;
using control::Weighting;
using suspd_test::config_error_of;
using suspd_test::source_dir;

namespace {
std::string write(const std::string& name, const std::string& text) {
    return suspd_test::write_file("suspd-config-weighting", name, text);
}
const std::string kBench = source_dir() + "/config/bench.yaml";
const std::string kSim = source_dir() + "/config/sim.yaml";
}  // namespace

TEST_CASE("config/metrics: scenarios default to the paper's Eq. (46)") {
    CHECK(config::load_scenario("paper-bump").metrics_weighting == Weighting::PaperEq46);
    CHECK(config::load_scenario(write("none.yaml", "duration: 2\n")).metrics_weighting == Weighting::PaperEq46);
}

TEST_CASE("config/metrics: a scenario takes each of the three words") {
    const std::pair<const char*, Weighting> cases[] = {
        {"paper-eq46", Weighting::PaperEq46}, {"iso2631-wk", Weighting::Iso2631Wk}, {"iso2631-wd", Weighting::Iso2631Wd}};
    for (const auto& [word, w] : cases) {
        INFO(word);
        const auto f = write(std::string(word) + ".yaml", std::string("metrics:\n  weighting: ") + word + "\n");
        CHECK(config::load_scenario(f).metrics_weighting == w);
        // And as an override on a shipped scenario.
        config::ScenarioOptions o;
        o.sets = {{"metrics.weighting", word}};
        CHECK(config::load_scenario("paper-bump", o).metrics_weighting == w);
    }
}

TEST_CASE("config/metrics: a bad weighting names file:line:col and the allowed words") {
    const auto f = write("bad.yaml", "duration: 2\nmetrics:\n  weighting: wk\n");
    CHECK(config_error_of([&] { config::load_scenario(f); }) ==
          f + ":3:14: metrics.weighting: 'wk' is not allowed; allowed: paper-eq46, iso2631-wk, iso2631-wd");
    config::ScenarioOptions o;
    o.sets = {{"metrics.weighting", "ISO2631-WK"}};
    CHECK(config_error_of([&] { config::load_scenario("paper-bump", o); }) ==
          "(--set) metrics.weighting: 'ISO2631-WK' is not allowed; allowed: paper-eq46, iso2631-wk, iso2631-wd");
}

TEST_CASE("config/metrics: an unknown key under metrics is refused") {
    const auto f = write("typo.yaml", "metrics:\n  weighing: iso2631-wk\n");
    const std::string msg = config_error_of([&] { config::load_scenario(f); });
    CHECK_THAT(msg, Catch::Contains(f + ":2:3: metrics.weighing: unknown key (did you mean 'weighting'?)"));
    CHECK_THAT(msg, Catch::Contains("allowed here: weighting"));
    const auto g = write("notmap.yaml", "metrics: iso2631-wk\n");
    CHECK(config_error_of([&] { config::load_scenario(g); }) == g + ":1:10: metrics: expected a mapping of keys");
}

TEST_CASE("config/metrics: Annex A needs a plant rate of 500 Hz, Eq. (46) does not") {
    const auto f = write("slow.yaml", "sim:\n  plant_rate: 400\ncontrol:\n  rate: 200\nmetrics:\n  weighting: iso2631-wk\n");
    CHECK(config_error_of([&] { config::load_scenario(f); }) ==
          f + ":6:14: metrics.weighting: iso2631-wk needs sim.plant_rate >= 500 Hz (the metrics run at that rate), "
              "sim.plant_rate is 400 Hz; allowed at that rate: paper-eq46");
    const auto g = write("slow-eq46.yaml", "sim:\n  plant_rate: 400\ncontrol:\n  rate: 200\n");
    CHECK(config::load_scenario(g).metrics_weighting == Weighting::PaperEq46);
    const auto h = write("ok.yaml", "sim:\n  plant_rate: 500\ncontrol:\n  rate: 500\nmetrics:\n  weighting: iso2631-wd\n");
    CHECK(config::load_scenario(h).metrics_weighting == Weighting::Iso2631Wd);
}

TEST_CASE("config/metrics: daemon configs default to Wk, bench.yaml says so, sim.yaml inherits it") {
    CHECK(config::DaemonConfig{}.metrics_weighting == Weighting::Iso2631Wk);
    CHECK(config::load_daemon_config(kBench).metrics_weighting == Weighting::Iso2631Wk);
    CHECK(config::load_daemon_config(kSim).metrics_weighting == Weighting::Iso2631Wk);
    CHECK(config::load_daemon_config(write("empty.yaml", "{}\n")).metrics_weighting == Weighting::Iso2631Wk);
    CHECK(config::load_daemon_config(kSim, {{"metrics.weighting", "paper-eq46"}}).metrics_weighting ==
          Weighting::PaperEq46);
    const auto f = write("d-wd.yaml", "extends: " + kBench + "\nmetrics:\n  weighting: iso2631-wd\n");
    CHECK(config::load_daemon_config(f).metrics_weighting == Weighting::Iso2631Wd);
    // A slow loop is still a valid daemon config: only weighting its recordings needs 500 Hz.
    CHECK(config::load_daemon_config(source_dir() + "/config/vm-comedi-test.yaml").metrics_weighting ==
          Weighting::Iso2631Wk);
}

TEST_CASE("config/metrics: a bad daemon weighting names file:line:col and the allowed words") {
    const auto f = write("d-bad.yaml", "loop:\n  rate: 1000\nmetrics:\n  weighting: iso2631-wc\n");
    CHECK(config_error_of([&] { config::load_daemon_config(f); }) ==
          f + ":4:14: metrics.weighting: 'iso2631-wc' is not allowed; allowed: paper-eq46, iso2631-wk, iso2631-wd");
    CHECK(config_error_of([&] { config::load_daemon_config(kBench, {{"metrics.weighting", "7"}}); }) ==
          "(--set) metrics.weighting: '7' is not allowed; allowed: paper-eq46, iso2631-wk, iso2631-wd");
    const auto g = write("d-typo.yaml", "metric:\n  weighting: iso2631-wk\n");
    CHECK_THAT(config_error_of([&] { config::load_daemon_config(g); }),
               Catch::Contains(g + ":1:1: metric: unknown key (did you mean 'metrics'?)"));
}
