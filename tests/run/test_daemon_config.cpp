// The daemon's configuration: one test per kind of mistake, checking the message text.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <functional>

#include "suspd/config/daemon_config.hpp"

using namespace suspd;

namespace {
const std::string kBench = std::string(SUSPD_SOURCE_DIR) + "/config/bench.yaml";

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const config::ConfigError& e) {
        return e.what();
    }
    return "(no error)";
}
std::string write_tmp(const std::string& name, const std::string& text) {
    const auto dir = std::filesystem::temp_directory_path() / "suspd-daemon-config";
    std::filesystem::create_directories(dir);
    const auto p = dir / name;
    std::ofstream(p) << text;
    return p.string();
}
}  // namespace

TEST_CASE("the shipped daemon configs load, and say what the bench is") {
    const auto c = config::load_daemon_config(kBench);
    CHECK(c.backend == "comedi");
    CHECK(c.channels.board == "pci-6229");
    CHECK(c.channels.chassis.kind == drivers::PositionChannel::Kind::Counter);
    CHECK(c.channels.road.kind == drivers::PositionChannel::Kind::Analog);
    CHECK(c.channels.accel.gain == Approx(1.0 / 0.10194));  // 1 V/g
    CHECK(c.channels.valve.safe_v == Approx(5.0));
    CHECK(c.loop.rate_hz == Approx(1000.0));
    CHECK(c.gains.lambda == Approx(10.0));  // from gains/paper.yaml
    CHECK_NOTHROW(config::load_daemon_config(std::string(SUSPD_SOURCE_DIR) + "/config/sim.yaml"));
}

TEST_CASE("an unknown key: file:line:col, the key, and what is allowed") {
    const auto f = write_tmp("k.yaml", "loop:\n  rate: 500\n  priorty: 90\n");
    CHECK_THAT(error_of([&] { config::load_daemon_config(f); }),
               Catch::StartsWith(f + ":3:3: loop.priorty: unknown key (did you mean 'priority'?)"));
}

TEST_CASE("a rate out of bounds") {
    const auto f = write_tmp("r.yaml", "loop:\n  rate: 50000\n");
    CHECK(error_of([&] { config::load_daemon_config(f); }) ==
          f + ":2:9: loop.rate: 50000 is out of range; allowed [10, 20000] Hz");
}

TEST_CASE("a third counter is refused: the 6229 has two") {
    const auto f = write_tmp("c.yaml", "channels:\n  road:\n    type: counter\n    counter: 1\n");
    const std::string msg = error_of([&] { config::load_daemon_config(f); });
    CHECK_THAT(msg, Catch::Contains(f + ":") && Catch::Contains("channels") && Catch::Contains("counter"));
}

TEST_CASE("a counter index the card lacks") {
    const auto f = write_tmp("c2.yaml", "channels:\n  wheel:\n    counter: 2\n");
    CHECK(error_of([&] { config::load_daemon_config(f); }) ==
          f + ":3:14: channels.wheel.counter: 2 is out of range; allowed an integer in [0, 1]");
}

TEST_CASE("a safe voltage outside the valve's range") {
    const auto f = write_tmp("v.yaml", "channels:\n  valve:\n    safe: 12\n");
    CHECK(error_of([&] { config::load_daemon_config(f); }) ==
          f + ":3:11: channels.valve.safe: 12 is out of range; allowed [0, 10] V");
}

TEST_CASE("an unstable gain in the daemon config") {
    const auto f = write_tmp("g.yaml", "gains:\n  eta: -20\n");
    CHECK(error_of([&] { config::load_daemon_config(f); }) ==
          f + ":2:8: gains.eta: -20 is out of range; allowed (0, 200] m/s^2");
}

TEST_CASE("gains given twice") {
    const auto f = write_tmp("gg.yaml", "gains_file: " + std::string(SUSPD_SOURCE_DIR) +
                                            "/config/gains/paper.yaml\ngains:\n  eta: 5\n");
    CHECK_THAT(error_of([&] { config::load_daemon_config(f); }),
               Catch::Contains("gains: give either gains_file or gains, not both"));
}

TEST_CASE("a wrong reference word and a wrong backend") {
    const auto a = write_tmp("a.yaml", "channels:\n  accel:\n    aref: single\n");
    CHECK(error_of([&] { config::load_daemon_config(a); }) ==
          a + ":3:11: channels.accel.aref: 'single' is not allowed; allowed: ground, common, diff, other");
    const auto b = write_tmp("b.yaml", "daq:\n  backend: labview\n");
    CHECK(error_of([&] { config::load_daemon_config(b); }) ==
          b + ":2:12: daq.backend: 'labview' is not allowed; allowed: comedi, sim");
}

TEST_CASE("a telemetry queue that is not a power of two") {
    const auto f = write_tmp("q.yaml", "recording:\n  queue_ticks: 5000\n");
    CHECK(error_of([&] { config::load_daemon_config(f); }) ==
          f + ":2:16: recording.queue_ticks: must be a power of two");
}

TEST_CASE("gain requests are validated exactly like the files") {
    const control::Gains base;
    CHECK(error_of([&] { config::apply_gain_overrides(base, {{"v2", "0"}}); }) ==
          "(request) v2: 0 is out of range; allowed (0, 1000] 1/s");
    CHECK(error_of([&] { config::apply_gain_overrides(base, {{"switching", "bang"}}); }) ==
          "(request) switching: 'bang' is not allowed; allowed: sat, sign");
    const auto g = config::apply_gain_overrides(base, {{"lambda", "12"}, {"eta", "15"}});
    CHECK(g.lambda == 12.0);
    CHECK(g.eta == 15.0);
    CHECK(g.v1 == base.v1);
}
