// Inputs that used to crash the loaders (uncaught exceptions, SIGSEGV, stack overflow):
// each must now be one ConfigError naming the file or the key, and nothing else.
#include <catch2/catch.hpp>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>

#include "suspd/config/daemon_config.hpp"
#include "suspd/config/scenario.hpp"
#include "test_util.hpp"

using namespace suspd;
using suspd_test::config_error_of;
using suspd_test::source_dir;

namespace {
const std::string kSim = source_dir() + "/config/sim.yaml";
const std::string kDir = "suspd-robustness";

std::string write(const std::string& name, const std::string& text) { return suspd_test::write_file(kDir, name, text); }
std::string nested(std::size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }
}  // namespace

TEST_CASE("config/robust: a directory is not a YAML file (was: basic_filebuf::underflow)") {
    const std::string dir = std::filesystem::temp_directory_path().string();
    CHECK(config_error_of([&] { config::load_daemon_config(dir); }) == dir + ": is a directory, not a YAML file");
    CHECK(config_error_of([&] { config::load_scenario(dir); }) == dir + ": is a directory, not a YAML file");
    CHECK(config_error_of([&] { config::load_gains_file(dir); }) == dir + ": is a directory, not a YAML file");
    config::ScenarioOptions o;
    o.gains_file = dir;
    CHECK(config_error_of([&] { config::load_scenario("paper-bump", o); }) == dir + ": is a directory, not a YAML file");
    // gains_file and extends pointing at a directory.
    const std::string g = write("gains-dir.yaml", "gains_file: " + dir + "\n");
    CHECK_THAT(config_error_of([&] { config::load_daemon_config(g); }), Catch::EndsWith(": is a directory, not a YAML file"));
    const std::string e = write("extends-dir.yaml", "extends: " + dir + "\n");
    CHECK_THAT(config_error_of([&] { config::load_daemon_config(e); }), Catch::EndsWith(": is a directory, not a YAML file"));
}

TEST_CASE("config/robust: a FIFO is refused without blocking") {
    const auto fifo = (std::filesystem::temp_directory_path() / kDir / "fifo.yaml").string();
    std::filesystem::create_directories(std::filesystem::path(fifo).parent_path());
    ::unlink(fifo.c_str());
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    // No writer ever opens it: a blocking open or read would hang this test.
    CHECK_THAT(config_error_of([&] { config::load_daemon_config(fifo); }), Catch::Contains("is not a regular file"));
    CHECK_THAT(config_error_of([&] { config::load_scenario(fifo); }), Catch::Contains("is not a regular file"));
    CHECK_THAT(config_error_of([&] { config::load_gains_file(fifo); }), Catch::Contains("is not a regular file"));
    // A CSV road that is a FIFO.
    config::ScenarioOptions o;
    o.road_csv = fifo;
    const config::Scenario sc = config::load_scenario("paper-bump", o);
    CHECK_THAT(config_error_of([&] { (void)config::make_road(sc.road); }), Catch::Contains("is not a regular file"));
    ::unlink(fifo.c_str());
    CHECK_THAT(config_error_of([] { config::load_gains_file("/dev/zero"); }), Catch::Contains("is not a regular file"));
}

TEST_CASE("config/robust: an empty key or key component is an error naming it (was: SIGSEGV)") {
    const control::Gains base;
    for (const std::string key : {"", ".", "a..b", "gains.", ".lambda", "adaptive..kappa"}) {
        INFO("key '" << key << "'");
        const std::string msg = "--set '" + key + "': empty key component; expected a dotted path like gains.lambda";
        CHECK(config_error_of([&] { config::apply_gain_overrides(base, {{key, "0"}}); }) == msg);
        CHECK(config_error_of([&] { config::load_daemon_config(kSim, {{key, "0"}}); }) == msg);
        config::ScenarioOptions o;
        o.sets = {{key, "0"}};
        CHECK(config_error_of([&] { config::load_scenario("paper-bump", o); }) == msg);
        CHECK(config_error_of([&] { config::load_gains_file(source_dir() + "/config/gains/paper.yaml", {{key, "1"}}); }) ==
              msg);
    }
}

TEST_CASE("config/robust: a value that aliases itself is an error (was: stack overflow)") {
    const std::string msg = "--set gains.lambda=&a [*a]: nested deeper than 32 levels (or an alias that contains itself)";
    config::ScenarioOptions o;
    o.sets = {{"gains.lambda", "&a [*a]"}};
    CHECK(config_error_of([&] { config::load_scenario("paper-bump", o); }) == msg);
    CHECK(config_error_of([&] { config::apply_gain_overrides({}, {{"lambda", "&a [*a]"}}); }) ==
          "--set lambda=&a [*a]: nested deeper than 32 levels (or an alias that contains itself)");
    CHECK_THAT(config_error_of([&] { config::apply_gain_overrides({}, {{"adaptive", "&m {kappa: *m}"}}); }),
               Catch::Contains("an alias that contains itself"));
    // In a file nothing walks the tree but the schema, which stops at the first non-scalar;
    // through `extends:` the merge walks it, with the same bound.
    const std::string f = write("alias.yaml", "gains: &a\n  lambda: *a\n");
    // The alias is the anchored mapping itself, so the mark is the anchor's (1:8).
    CHECK(config_error_of([&] { config::load_daemon_config(f); }) == f + ":1:8: gains.lambda: expected a number 1/s");
    const std::string base = write("alias-base.yaml", "loop: &l\n  x: *l\n");
    const std::string child = write("alias-child.yaml", "extends: alias-base.yaml\nloop: &m\n  x: *m\n");
    CHECK_THAT(config_error_of([&] { config::load_daemon_config(child); }), Catch::Contains("nested deeper than 32"));
    CHECK_THAT(config_error_of([&] { config::load_daemon_config(base); }), Catch::Contains("loop.x: unknown key"));
}

TEST_CASE("config/robust: 100000 levels of nesting, in a file or a value, are an error") {
    const std::string deep = nested(100000);
    const std::string f = write("deep.yaml", "gains:\n  lambda: " + deep + "\n");
    CHECK_THAT(config_error_of([&] { config::load_daemon_config(f); }),
               Catch::StartsWith(f + ":") && Catch::Contains("YAML nested too deeply"));
    CHECK_THAT(config_error_of([&] { config::load_scenario(f); }), Catch::Contains("YAML nested too deeply"));
    CHECK_THAT(config_error_of([&] { config::load_gains_file(f); }), Catch::Contains("YAML nested too deeply"));
    CHECK_THAT(config_error_of([&] { config::apply_gain_overrides({}, {{"lambda", deep}}); }),
               Catch::StartsWith("--set lambda=[[[") && Catch::Contains("cannot parse the value: nested too deeply"));
    // Deep, but within yaml-cpp's limit: our own bound.
    CHECK_THAT(config_error_of([&] { config::apply_gain_overrides({}, {{"lambda", nested(100)}}); }),
               Catch::Contains("nested deeper than 32 levels"));
}

TEST_CASE("config/robust: over-long names are ConfigErrors (was: std::filesystem_error)") {
    const std::string name251(251, 'x');
    // A scenario name of 251 characters: name + ".yaml" exceeds NAME_MAX.
    CHECK_THAT(config_error_of([&] { config::load_scenario(name251); }),
               Catch::StartsWith("unknown scenario '" + name251 + "'"));
    const std::string sim = write("long-scenario.yaml", "extends: " + kSim + "\nsim:\n  scenario: " + name251 + "\n");
    CHECK_THAT(config_error_of([&] { config::load_daemon_config(sim); }),
               Catch::StartsWith(sim + ":3:13: sim.scenario: unknown scenario"));
    // A CSV road name of 300 bytes in a scenario given with a directory part.
    const std::string dir = (std::filesystem::temp_directory_path() / kDir).string();
    write("long-road.yaml", "road:\n  type: csv\n  file: " + std::string(300, 'r') + ".csv\n");
    const std::string cwd = std::filesystem::current_path().string();
    std::filesystem::current_path(dir);
    const std::string msg = config_error_of([] { (void)config::make_road(config::load_scenario("./long-road.yaml").road); });
    std::filesystem::current_path(cwd);
    CHECK_THAT(msg, Catch::Contains("cannot open file: File name too long"));
    // Long names everywhere else a file is named.
    const std::string long_path = "/tmp/" + std::string(300, 'y') + ".yaml";
    for (const auto& f : {std::function<void()>([&] { config::load_daemon_config(long_path); }),
                          std::function<void()>([&] { config::load_scenario(long_path); }),
                          std::function<void()>([&] { config::load_gains_file(long_path); })}) {
        CHECK_THAT(config_error_of(f), Catch::Contains("File name too long") || Catch::Contains("no such scenario"));
    }
}

TEST_CASE("config/robust: a top level that is not a mapping, with overrides") {
    const std::string f = write("scalar.yaml", "just a word\n");
    CHECK(config_error_of([&] { config::load_daemon_config(f, {{"loop.rate", "100"}}); }) ==
          f + ":1:1: top level: expected a mapping of keys");
    CHECK(config_error_of([&] { config::ScenarioOptions o; o.sets = {{"duration", "1"}}; config::load_scenario(f, o); }) ==
          f + ":1:1: top level: expected a mapping of keys");
    CHECK(config_error_of([&] { config::load_gains_file(f, {{"eta", "1"}}); }) ==
          f + ":1:1: top level: expected a mapping of keys");
}
