// The daemon config's road servo (`channels.road_servo:`) and the simulated drive
// (`sim.servo:`): bench.yaml's values, the defaults, and a file:line error for each mistake.
#include <catch2/catch.hpp>

#include <string>

#include "suspd/config/daemon_config.hpp"
#include "test_util.hpp"

using namespace suspd;
using suspd_test::config_error_of;
using suspd_test::source_dir;

namespace {
const std::string kBench = source_dir() + "/config/bench.yaml";
const std::string kSim = source_dir() + "/config/sim.yaml";

std::string write(const std::string& name, const std::string& text) {
    return suspd_test::write_file("suspd-road-servo", name, text);
}
}  // namespace

TEST_CASE("config/road_servo: bench.yaml wires the drive on AO 1, sim.yaml inherits it") {
    const config::DaemonConfig bench = config::load_daemon_config(kBench);
    const drivers::RoadServoChannel& s = bench.channels.road_servo;
    CHECK(s.enabled);
    CHECK(s.channel == 1);
    CHECK(s.channel != bench.channels.valve.channel);
    CHECK(s.range == 0);
    CHECK(s.volts_per_m == 100.0);
    CHECK(s.offset_v == 0.0);
    CHECK(s.stroke_m == 0.04);
    CHECK(s.max_velocity == 0.2);
    CHECK(s.max_acceleration == 3.0);
    CHECK(s.ramp_s == 2.0);
    CHECK(s.max_following_error == 0.005);
    CHECK(s.following_error_s == 0.1);
    // The full stroke fits the +-10 V of the channel.
    CHECK(s.volts_per_m * s.stroke_m <= 10.0);

    const drivers::RoadServoChannel& t = config::load_daemon_config(kSim).channels.road_servo;
    CHECK(t.enabled);
    CHECK(t.channel == s.channel);
    CHECK(t.volts_per_m == s.volts_per_m);
    CHECK(t.stroke_m == s.stroke_m);
    CHECK(t.max_following_error == s.max_following_error);
}

TEST_CASE("config/road_servo: without the section the servo is disabled, with bench.yaml's numbers") {
    const config::DaemonConfig c = config::load_daemon_config(write("no-servo.yaml", "loop:\n  rate: 1000\n"));
    const drivers::RoadServoChannel& s = c.channels.road_servo;
    CHECK_FALSE(s.enabled);
    CHECK(s.channel == 1);
    CHECK(s.volts_per_m == 100.0);
    CHECK(s.stroke_m == 0.04);
    CHECK(s.max_acceleration == 3.0);
    // The VM config, whose bench emulator writes AO 1, says so itself.
    CHECK_FALSE(config::load_daemon_config(source_dir() + "/config/vm-comedi-test.yaml").channels.road_servo.enabled);
    // A negative scale is a drive wired the other way round: allowed.
    const auto neg = config::load_daemon_config(write("neg.yaml", "channels:\n  road_servo:\n    volts_per_m: -200\n"));
    CHECK(neg.channels.road_servo.volts_per_m == -200.0);
}

TEST_CASE("config/road_servo: each bad value names file:line:col, the key and the allowed range") {
    struct Case {
        const char* line;     // line 3, under channels.road_servo
        const char* message;  // after "FILE:3:"
    };
    const Case cases[] = {
        {"enabled: maybe", "14: channels.road_servo.enabled: 'maybe' is not true or false"},
        {"channel: 4", "14: channels.road_servo.channel: 4 is out of range; allowed an integer in [0, 3]"},
        {"channel: -1", "14: channels.road_servo.channel: -1 is out of range; allowed an integer in [0, 3]"},
        {"range: 16", "12: channels.road_servo.range: 16 is out of range; allowed an integer in [0, 15]"},
        {"volts_per_m: 0", "18: channels.road_servo.volts_per_m: must not be 0 (its sign is the drive's direction)"},
        {"volts_per_m: .nan",
         "18: channels.road_servo.volts_per_m: nan is out of range; allowed any finite number V/m"},
        {"offset: 11", "13: channels.road_servo.offset: 11 is out of range; allowed [-10, 10] V"},
        {"stroke: 0", "13: channels.road_servo.stroke: 0 is out of range; allowed > 0 m"},
        {"max_velocity: -0.1", "19: channels.road_servo.max_velocity: -0.1 is out of range; allowed > 0 m/s"},
        {"max_acceleration: 0", "23: channels.road_servo.max_acceleration: 0 is out of range; allowed > 0 m/s^2"},
        {"ramp: -1", "11: channels.road_servo.ramp: -1 is out of range; allowed >= 0 s"},
        {"max_following_error: 0", "26: channels.road_servo.max_following_error: 0 is out of range; allowed > 0 m"},
        {"following_error_s: -0.1",
         "24: channels.road_servo.following_error_s: -0.1 is out of range; allowed >= 0 s (0: never)"},
        {"strok: 0.04",
         "5: channels.road_servo.strok: unknown key (did you mean 'stroke'?); allowed here: enabled, channel, "
         "range, volts_per_m, offset, stroke, max_velocity, max_acceleration, ramp, max_following_error, "
         "following_error_s, lag_s"},
    };
    int i = 0;
    for (const Case& c : cases) {
        const std::string f = write("bad-" + std::to_string(i++) + ".yaml",
                                    std::string("channels:\n  road_servo:\n    ") + c.line + "\n");
        INFO(c.line);
        CHECK(config_error_of([&] { (void)config::load_daemon_config(f); }) == f + ":3:" + c.message);
    }
}

TEST_CASE("config/road_servo: cross-checks against the valve and the AO span, with file:line") {
    // The valve is on AO 0 (the bench wiring): an enabled servo there is refused at its channel.
    const std::string same = write("same-ao.yaml", "channels:\n  road_servo:\n    enabled: true\n    channel: 0\n");
    CHECK(config_error_of([&] { (void)config::load_daemon_config(same); }) ==
          same + ":4:14: channels.road_servo.channel: AO 0 is the valve's (channels.valve.channel): "
                 "the road servo needs its own AO channel");
    // A disabled servo writes nothing: its channel may be anything.
    const std::string off = write("same-ao-off.yaml", "channels:\n  road_servo:\n    enabled: false\n    channel: 0\n");
    CHECK(config::load_daemon_config(off).channels.road_servo.channel == 0);
    // Through --set on bench.yaml, at the value's origin.
    CHECK(config_error_of([] { (void)config::load_daemon_config(kBench, {{"channels.road_servo.channel", "0"}}); }) ==
          "(--set) channels.road_servo.channel: AO 0 is the valve's (channels.valve.channel): "
          "the road servo needs its own AO channel");
    // Moving the valve onto the servo's channel is the same conflict.
    CHECK_THAT(config_error_of([] { (void)config::load_daemon_config(kBench, {{"channels.valve.channel", "1"}}); }),
               Catch::StartsWith(kBench + ":") &&
                   Catch::EndsWith("channels.road_servo.channel: AO 1 is the valve's (channels.valve.channel): "
                                   "the road servo needs its own AO channel"));

    // |offset| + |volts_per_m| * stroke <= 10 V: 1 + 250 * 0.04 = 11 V.
    const std::string span = write("span.yaml", "channels:\n  road_servo:\n    offset: -1\n    volts_per_m: 250\n"
                                                "    stroke: 0.04\n");
    CHECK(config_error_of([&] { (void)config::load_daemon_config(span); }) ==
          span + ":5:13: channels.road_servo.stroke: |offset| + |volts_per_m| * stroke = 11 V exceeds the AO "
                 "channel's 10 V: lower volts_per_m, stroke or offset");
    // The same numbers without the offset fit exactly.
    CHECK(config::load_daemon_config(span, {{"channels.road_servo.offset", "0"}}).channels.road_servo.volts_per_m ==
          250.0);
}

TEST_CASE("config/sim.servo: sim.yaml's drive, the defaults, and the bounds") {
    const config::DaemonConfig sim = config::load_daemon_config(kSim);
    CHECK(sim.sim.servo.bandwidth_hz == 10.0);
    CHECK(sim.sim.servo.damping == 0.7);
    // bench.yaml says nothing: sim::ServoParams' defaults.
    const config::DaemonConfig bench = config::load_daemon_config(kBench);
    CHECK(bench.sim.servo.bandwidth_hz == sim::ServoParams{}.bandwidth_hz);
    CHECK(bench.sim.servo.damping == sim::ServoParams{}.damping);
    // The upper bounds are allowed, as written.
    const auto top =
        config::load_daemon_config(kSim, {{"sim.servo.bandwidth_hz", "1000"}, {"sim.servo.damping", "10"}});
    CHECK(top.sim.servo.bandwidth_hz == 1000.0);
    CHECK(top.sim.servo.damping == 10.0);

    struct Case {
        const char* line;
        const char* message;
    };
    const Case cases[] = {
        {"bandwidth_hz: 0", "19: sim.servo.bandwidth_hz: 0 is out of range; allowed (0, 1000] Hz"},
        {"bandwidth_hz: 1001", "19: sim.servo.bandwidth_hz: 1001 is out of range; allowed (0, 1000] Hz"},
        {"damping: 0", "14: sim.servo.damping: 0 is out of range; allowed (0, 10]"},
        {"damping: 10.5", "14: sim.servo.damping: 10.5 is out of range; allowed (0, 10]"},
        {"bandwith_hz: 5",
         "5: sim.servo.bandwith_hz: unknown key (did you mean 'bandwidth_hz'?); allowed here: bandwidth_hz, damping"},
    };
    int i = 0;
    for (const Case& c : cases) {
        const std::string f =
            write("servo-" + std::to_string(i++) + ".yaml", std::string("sim:\n  servo:\n    ") + c.line + "\n");
        INFO(c.line);
        CHECK(config_error_of([&] { (void)config::load_daemon_config(f); }) == f + ":3:" + c.message);
    }
    CHECK(config_error_of([] { (void)config::load_daemon_config(kSim, {{"sim.servo.damping", "-1"}}); }) ==
          "(--set) sim.servo.damping: -1 is out of range; allowed (0, 10]");
}
