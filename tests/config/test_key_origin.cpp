// Where the values a start-up refusal names were set (DaemonConfig::origins, key_origin),
// and the shipped configs' values that the systemd unit depends on.
#include <catch2/catch.hpp>

#include "suspd/config/daemon_config.hpp"
#include "test_util.hpp"

using namespace suspd;
using suspd_test::source_dir;

namespace {
const std::string kBench = source_dir() + "/config/bench.yaml";
const std::string kSim = source_dir() + "/config/sim.yaml";
}  // namespace

TEST_CASE("config/origins: a key names its file and line, through extends:, --set, or the default") {
    const auto c = config::load_daemon_config(kSim, {{"loop.priority", "50"}});
    CHECK(config::key_origin(c, "daq.backend") == kSim + ":5: daq.backend");   // sim.yaml's own
    CHECK(config::key_origin(c, "daq.device") == kBench + ":4: daq.device");   // from what it extends
    CHECK(config::key_origin(c, "loop.priority") == "(--set) loop.priority");
    CHECK(config::key_origin(c, "socket.group") == kSim + ":8: socket.group");
    const auto f = suspd_test::write_file("suspd-origins", "bare.yaml", "loop:\n  rate: 500\n");
    const auto bare = config::load_daemon_config(f);
    CHECK(config::key_origin(bare, "loop.priority") == "loop.priority (the default; not set in " + f + ")");
    CHECK(config::key_origin(c, "recording.dir") == kSim + ":10: recording.dir");
}

TEST_CASE("config/bench.yaml fits the unit: socket group suspd, recordings in the StateDirectory, priority <= LimitRTPRIO") {
    const auto c = config::load_daemon_config(kBench);
    CHECK(c.socket.path == "/run/suspd/control.sock");
    CHECK(c.socket.group == "suspd");
    CHECK(c.recording.dir == "/var/lib/suspd/recordings");
    CHECK(c.loop.priority <= 80);  // systemd/suspd.service: LimitRTPRIO=80
    CHECK(config::key_origin(c, "loop.priority") == kBench + ":61: loop.priority");
}

TEST_CASE("config/recording.dir must be absolute: socket names are confined to it") {
    const auto f = suspd_test::write_file("suspd-origins", "rel.yaml", "recording:\n  dir: recs\n");
    CHECK(suspd_test::config_error_of([&] { config::load_daemon_config(f); }) ==
          f + ":2:8: recording.dir: 'recs' is not an absolute path");
    CHECK(suspd_test::config_error_of([&] { config::load_daemon_config(kBench, {{"recording.dir", "\"\""}}); }) ==
          "(--set) recording.dir: '' is not an absolute path");
}
