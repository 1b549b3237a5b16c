// The refusals `suspd run` makes before it opens anything (startup_checks.hpp), judged on
// given ceilings rather than this machine's, and the capability query they rest on.
#include <linux/capability.h>
#include <sys/resource.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <string>

#include "suspd/config/daemon_config.hpp"
#include "suspd/realtime/rt_setup.hpp"
#include "suspd/service/startup_checks.hpp"

using namespace suspd;
using daemon::PriorityCeiling;

namespace {
config::DaemonConfig bench() {
    return config::load_daemon_config(std::string(SUSPD_SOURCE_DIR) + "/config/bench.yaml",
                                      {{"loop.priority", "50"}});
}
PriorityCeiling ceiling(long soft, long hard, bool cap = false) {
    PriorityCeiling c;
    c.soft = soft;
    c.hard = hard;
    c.cap_sys_nice = cap;
    return c;
}
}  // namespace

TEST_CASE("startup/priority ceiling: above RLIMIT_RTPRIO without CAP_SYS_NICE is refused, naming both and the unit") {
    const auto cfg = bench();
    CHECK(daemon::priority_ceiling_problem(cfg, ceiling(10, 10), "sim") ==
          "(--set) loop.priority 50 is above this process's real-time priority ceiling: RLIMIT_RTPRIO is 10 (hard "
          "10) and the process lacks CAP_SYS_NICE, so SCHED_FIFO 50 would be refused. Fix: lower loop.priority to "
          "10 or less, or raise the systemd unit's LimitRTPRIO= to 50 or more (suspd.service: LimitRTPRIO=80; from "
          "a shell: `prlimit --rtprio=50`); --allow-degraded runs anyway, without real-time guarantees");
    // No grant at all: on the card refused (nothing to lower to), on the simulated bench tolerated.
    const std::string none = daemon::priority_ceiling_problem(cfg, ceiling(0, 0), "comedi");
    CHECK_THAT(none, Catch::Contains("RLIMIT_RTPRIO is 0 (hard 0)") && Catch::Contains("Fix: raise the systemd unit's"));
    CHECK(daemon::priority_ceiling_problem(cfg, ceiling(0, 0), "sim").empty());
    // What fits.
    CHECK(daemon::priority_ceiling_problem(cfg, ceiling(50, 50), "comedi").empty());
    CHECK(daemon::priority_ceiling_problem(cfg, ceiling(-1, -1), "comedi").empty());  // unlimited
    CHECK(daemon::priority_ceiling_problem(cfg, ceiling(0, 0, true), "comedi").empty());
    CHECK_THAT(daemon::priority_ceiling_problem(cfg, ceiling(49, -1), "comedi"), Catch::Contains("(hard unlimited)"));
}

TEST_CASE("startup/the missing card names the device, where it was set, and both ways to the simulated bench") {
    const auto cfg = bench();
    const std::string file = std::string(SUSPD_SOURCE_DIR) + "/config/bench.yaml";
    CHECK(daemon::missing_card_message(cfg, "") ==
          "the DAQ card is missing: /dev/comedi0 does not exist (" + file +
              ":4: daq.device). Is the pci-6229 installed and its driver loaded (`modprobe ni_pcimio`; `ls "
              "/dev/comedi*`)? To run on the simulated bench instead, set `daq.backend: sim` in " + file +
              ", or pass --backend sim");
    CHECK_THAT(daemon::missing_card_message(cfg, "comedi"),
               Catch::EndsWith("instead, pass --backend sim instead of --backend comedi"));
    CHECK(daemon::device_node_missing("/nonexistent-suspd/comedi0"));
    CHECK(daemon::device_node_missing("/dev/null/comedi0"));  // ENOTDIR
    CHECK_FALSE(daemon::device_node_missing("/dev/null"));
}

TEST_CASE("startup/socket.group: an unknown group is named with its origin, an empty one is no check") {
    auto cfg = bench();
    cfg.socket.group = "no-such-group-suspd";
    CHECK_THAT(daemon::socket_group_problem(cfg),
               Catch::StartsWith(std::string(SUSPD_SOURCE_DIR) +
                                 "/config/bench.yaml:82: socket.group \"no-such-group-suspd\": no such group"));
    cfg.socket.group = "";
    CHECK(daemon::socket_group_problem(cfg).empty());
}

TEST_CASE("startup/has_capability reads the effective set, as /proc/self/status shows it") {
    std::ifstream in("/proc/self/status");
    std::string line;
    unsigned long long eff = 0;
    while (std::getline(in, line))
        if (line.rfind("CapEff:", 0) == 0) eff = std::stoull(line.substr(7), nullptr, 16);
    for (int cap : {CAP_CHOWN, CAP_SYS_NICE, CAP_IPC_LOCK, CAP_SYS_RESOURCE})
        CHECK(daemon::has_capability(cap) == (((eff >> cap) & 1ULL) != 0));
    CHECK_FALSE(daemon::has_capability(-1));
    CHECK_FALSE(daemon::has_capability(64));
}

TEST_CASE("startup/priority_ceiling raises the soft RLIMIT_RTPRIO to the hard one when the priority needs it") {
    rlimit rl{};
    REQUIRE(::getrlimit(RLIMIT_RTPRIO, &rl) == 0);
    if (rl.rlim_max == 0 || rl.rlim_max == RLIM_INFINITY || daemon::has_capability(CAP_SYS_NICE)) {
        WARN("skipped: needs a finite hard RLIMIT_RTPRIO above 0 and no CAP_SYS_NICE");
        return;
    }
    const rlimit low{0, rl.rlim_max};
    REQUIRE(::setrlimit(RLIMIT_RTPRIO, &low) == 0);
    const PriorityCeiling c = daemon::priority_ceiling(static_cast<int>(rl.rlim_max));
    CHECK(c.raised);
    CHECK(c.soft == static_cast<long>(rl.rlim_max));
    CHECK(c.allows(static_cast<int>(rl.rlim_max)));
    ::setrlimit(RLIMIT_RTPRIO, &rl);
}
