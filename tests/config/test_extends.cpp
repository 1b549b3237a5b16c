// `extends:` for daemon configs: sim.yaml is bench.yaml plus its differences.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "config_compare.hpp"
#include "suspd/config/daemon_config.hpp"
#include "test_util.hpp"

using namespace suspd;
using suspd_test::config_error_of;
using suspd_test::source_dir;

namespace {
const std::string kBench = source_dir() + "/config/bench.yaml";
const std::string kSim = source_dir() + "/config/sim.yaml";

// config/sim.yaml as it was before `extends:` (comments dropped, gains_file made absolute):
// the values the rewritten file must still give, bit for bit.
std::string old_sim_yaml() {
    std::string s = R"(daq:
  backend: sim
  device: /dev/comedi0
  board: pci-6229
  calibration_file: ""
channels:
  chassis:
    type: counter
    counter: 0
    pfi_a: 8
    pfi_b: 10
    pfi_z: -1
    m_per_count: 1.0e-5
    direction: 1
  wheel:
    type: counter
    counter: 1
    pfi_a: 3
    pfi_b: 11
    pfi_z: -1
    m_per_count: 1.0e-5
    direction: 1
  road:
    type: analog
    channel: 0
    range: 0
    aref: diff
    m_per_volt: 0.01
    offset: 0.0
  accel:
    channel: 1
    range: 0
    aref: diff
    sensitivity: 0.10194
  valve:
    channel: 0
    v_min: 0.0
    v_max: 10.0
    bias: 5.0
    safe: 5.0
    slew: 0.0
  zero_samples: 500
loop:
  rate: 1000
  priority: 80
  cpu: 1
  controller: smc-ndob
model:
  ms0: 30.0
  ks: 26140.0
  Aas: 0.0047
  kin: 6.0e4
gains_file: @GAINS@
estimator:
  accel_noise: 0.05
  position_noise: 1.0e-5
supervisor:
  rattle_space: 0.04
  deflection_frac: 0.9
  acc_limit: 40.0
socket:
  path: /tmp/suspd-sim.sock
  group: ""
recording:
  dir: /tmp
sim:
  scenario: paper-bump
  repeat: true
)";
    s.replace(s.find("@GAINS@"), 7, source_dir() + "/config/gains/paper.yaml");
    return s;
}

std::string write(const std::string& name, const std::string& text) {
    return suspd_test::write_file("suspd-extends", name, text);
}
}  // namespace

TEST_CASE("config/extends: sim.yaml gives exactly the values of the old, repeated sim.yaml") {
    const config::DaemonConfig now = config::load_daemon_config(kSim);
    config::DaemonConfig before = config::load_daemon_config(write("old-sim.yaml", old_sim_yaml()));
    // The one deliberate difference: sim.yaml tolerates the longer gaps of a machine
    // without PREEMPT_RT (the stall limit did not exist before).
    CHECK(now.supervisor.max_gap_s == 0.05);
    before.supervisor.max_gap_s = now.supervisor.max_gap_s;
    // And the road servo bench.yaml has wired since (the old file had no road_servo section).
    CHECK(now.channels.road_servo.enabled);
    CHECK_FALSE(before.channels.road_servo.enabled);
    before.channels.road_servo.enabled = true;
    suspd_test::check_same_config(now, before);
    CHECK(now.backend == "sim");
    CHECK(now.socket.path == "/tmp/suspd-sim.sock");
    CHECK(now.socket.group.empty());
    CHECK(now.recording.dir == "/tmp");
    CHECK(now.sim.scenario == "paper-bump");
    CHECK(now.sim.repeat);
    CHECK(now.gains_file == source_dir() + "/config/gains/paper.yaml");
    // The channel map is the bench's.
    suspd_test::check_same_channels(now.channels, config::load_daemon_config(kBench).channels);
}

TEST_CASE("config/extends: the files are recorded, the text is the merged effective config") {
    const config::DaemonConfig c = config::load_daemon_config(kSim, {{"loop.rate", "500"}});
    CHECK(c.file == kSim);
    CHECK(c.files == std::vector<std::string>{kSim, source_dir() + "/config/bench.yaml"});
    CHECK(config::load_daemon_config(kBench).files == std::vector<std::string>{kBench});
    CHECK_THAT(c.text, Catch::Contains("backend: sim") && Catch::Contains("pfi_a: 8") &&
                           Catch::Contains("path: /tmp/suspd-sim.sock") && Catch::Contains("rate: 500"));
    CHECK_THAT(c.text, !Catch::Contains("extends"));
    // The text stands on its own: loaded from anywhere it gives the same config.
    const config::DaemonConfig again = config::load_daemon_config(write("effective.yaml", c.text));
    suspd_test::check_same_config(again, c);
    CHECK(again.files.size() == 1);
}

TEST_CASE("config/extends: an error names the file and line the key was written in") {
    const std::string base = write("base.yaml", "daq:\n  backend: comedi\nloop:\n  rate: 1000\n  priorty: 90\n");
    const std::string child = write("child.yaml", "extends: base.yaml\ndaq:\n  backend: sim\n");
    // The typo sits in base.yaml, line 5, column 3: reached through child.yaml it is still there.
    CHECK_THAT(config_error_of([&] { config::load_daemon_config(child); }),
               Catch::StartsWith(base + ":5:3: loop.priorty: unknown key (did you mean 'priority'?)"));
    const std::string good = write("good.yaml", "daq:\n  backend: comedi\nloop:\n  rate: 1000\n");
    const std::string bad = write("bad.yaml", "extends: good.yaml\nloop:\n  rate: 50000\n");
    CHECK(config_error_of([&] { config::load_daemon_config(bad); }) ==
          bad + ":3:9: loop.rate: 50000 is out of range; allowed [10, 20000] Hz");
    // A key only the extending file has, and a value inside a merged section.
    const std::string extra = write("extra.yaml", "extends: good.yaml\nsocket:\n  paht: /x\n");
    CHECK_THAT(config_error_of([&] { config::load_daemon_config(extra); }),
               Catch::StartsWith(extra + ":3:3: socket.paht: unknown key"));
    const std::string merged = write("merged.yaml", "extends: good.yaml\nloop:\n  priority: 100\n");
    CHECK(config_error_of([&] { config::load_daemon_config(merged); }) ==
          merged + ":3:13: loop.priority: 100 is out of range; allowed an integer in [1, 99]");
    // --set over a merged tree still says (--set).
    CHECK(config_error_of([&] { config::load_daemon_config(kSim, {{"loop.rate", "1"}}); }) ==
          "(--set) loop.rate: 1 is out of range; allowed [10, 20000] Hz");
}

TEST_CASE("config/extends: mappings merge, the extending file's keys win") {
    const std::string base = write("m-base.yaml", "loop:\n  rate: 500\n  priority: 70\nsupervisor:\n  acc_limit: 30\n");
    const std::string child = write("m-child.yaml", "extends: m-base.yaml\nloop:\n  priority: 60\n");
    const auto c = config::load_daemon_config(child);
    CHECK(c.loop.rate_hz == 500.0);  // from the base
    CHECK(c.loop.priority == 60);    // the extending file wins
    CHECK(c.supervisor.acc_limit == 30.0);
    // Three levels: the nearest file wins.
    const std::string top = write("m-top.yaml", "extends: m-child.yaml\nloop:\n  rate: 250\n");
    const auto t = config::load_daemon_config(top);
    CHECK(t.loop.rate_hz == 250.0);
    CHECK(t.loop.priority == 60);
    CHECK(t.files.size() == 3);
}

TEST_CASE("config/extends: gains_file is relative to the file that names it") {
    const auto dir = std::filesystem::temp_directory_path() / "suspd-extends" / "elsewhere";
    std::filesystem::create_directories(dir);
    const std::string child = suspd_test::write_file("suspd-extends/elsewhere", "bench-child.yaml",
                                                     "extends: " + kBench + "\nloop:\n  rate: 500\n");
    const auto c = config::load_daemon_config(child);
    CHECK(c.gains_file == source_dir() + "/config/gains/paper.yaml");
    CHECK(c.loop.rate_hz == 500.0);
}

TEST_CASE("config/extends: cycles, depth and missing files are clear errors") {
    const std::string a = write("cycle-a.yaml", "extends: cycle-b.yaml\n");
    const std::string b = write("cycle-b.yaml", "extends: cycle-a.yaml\n");
    CHECK_THAT(config_error_of([&] { config::load_daemon_config(a); }),
               Catch::StartsWith(b + ":1:10: extends: a cycle: ") && Catch::Contains("cycle-a.yaml -> ") &&
                   Catch::Contains("cycle-b.yaml -> "));
    const std::string self = write("self.yaml", "extends: self.yaml\n");
    CHECK_THAT(config_error_of([&] { config::load_daemon_config(self); }), Catch::Contains("a cycle"));
    // A chain of ten files: nine steps of extends, one more than allowed.
    for (int i = 0; i < 9; ++i)
        write("deep" + std::to_string(i) + ".yaml", "extends: deep" + std::to_string(i + 1) + ".yaml\n");
    write("deep9.yaml", "loop:\n  rate: 100\n");
    CHECK_THAT(config_error_of([&] { config::load_daemon_config(write("deep0.yaml", "extends: deep1.yaml\n")); }),
               Catch::Contains("extends: more than 8 levels of extends"));
    CHECK(config::load_daemon_config(write("deep1.yaml", "extends: deep2.yaml\n")).loop.rate_hz == 100.0);
    const std::string lost = write("lost.yaml", "extends: no-such-base.yaml\n");
    CHECK_THAT(config_error_of([&] { config::load_daemon_config(lost); }),
               Catch::StartsWith(lost + ":1:10: extends: ") && Catch::EndsWith("no-such-base.yaml: cannot open file"));
    const std::string list = write("list.yaml", "extends: [a.yaml]\n");
    CHECK(config_error_of([&] { config::load_daemon_config(list); }) ==
          list + ":1:10: extends: expected the name of a daemon config file");
}

TEST_CASE("config/extends: the other shipped configs still load") {
    const auto vm = config::load_daemon_config(source_dir() + "/config/vm-comedi-test.yaml");
    CHECK(vm.backend == "comedi");
    CHECK(vm.channels.board == "comedi_test");
    CHECK(vm.loop.rate_hz == 200.0);
    CHECK(vm.gains.phi == 0.3);
    CHECK(vm.supervisor.stuck_s == 10.0);
    CHECK(vm.supervisor.max_saturated_s == 2.0);
    CHECK(vm.files.size() == 1);
    // Its bench emulator writes the AO channels, AO 1 among them: no servo there.
    CHECK_FALSE(vm.channels.road_servo.enabled);
}

TEST_CASE("config/extends: the built-in default wiring is bench.yaml's") {
    // A config that says nothing about channels gets the same map as bench.yaml writes.
    auto bare = config::load_daemon_config(write("bare.yaml", "loop:\n  rate: 1000\n"));
    // All but one value: the road servo is bench.yaml's, but moves nothing until enabled.
    CHECK_FALSE(bare.channels.road_servo.enabled);
    bare.channels.road_servo.enabled = true;
    suspd_test::check_same_channels(bare.channels, config::load_daemon_config(kBench).channels);
}
