// `suspd run` fitted to its unit: what it refuses before it touches the card (the card
// missing, a priority above RLIMIT_RTPRIO, the socket's group) and with which exit status,
// the bench config on the simulated bench, and READY=1 only once it can be served.
#include <filesystem>
#include <linux/capability.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>

#include "daemon_process.hpp"
#include "suspd/realtime/rt_setup.hpp"

using namespace suspd;
using namespace suspd::test_process;
namespace fs = std::filesystem;

namespace {

const std::string kSrc = SUSPD_SOURCE_DIR;

int code(int st) { return WIFEXITED(st) ? WEXITSTATUS(st) : -1000 - (WIFSIGNALED(st) ? WTERMSIG(st) : 0); }

std::string write(const std::string& name, const std::string& text) {
    const auto p = Daemon::dir() / name;
    std::ofstream(p) << text;
    return p.string();
}

// Whether `args` runs and exits 0 (can this machine do what a test needs?).
bool succeeds(std::vector<std::string> args) {
    const pid_t pid = spawn(std::move(args), (Daemon::dir() / "probe.log").string());
    int st = 0;
    ::waitpid(pid, &st, 0);
    return code(st) == 0;
}

// Runs the daemon without CAP_SYS_NICE (root has it), under RLIMIT_RTPRIO `rtprio`.
// Empty when this machine cannot arrange that.
std::vector<std::string> unprivileged(int rtprio) {
    std::vector<std::string> p = {"/usr/bin/prlimit", "--rtprio=" + std::to_string(rtprio)};
    if (daemon::has_capability(CAP_SYS_NICE))
        for (const char* a : {"/usr/bin/setpriv", "--inh-caps=-sys_nice", "--bounding-set=-sys_nice"}) p.push_back(a);
    std::vector<std::string> probe = p;
    probe.push_back("/bin/true");
    return succeeds(probe) ? p : std::vector<std::string>{};
}

Daemon::Options with(std::string config, std::vector<std::string> prefix = {}) {
    Daemon::Options o;
    o.config = std::move(config);
    o.prefix = std::move(prefix);
    return o;
}

}  // namespace

TEST_CASE("the card missing: exit 2 before anything is opened, naming the device, its config line and the sim switch") {
    const std::string cfg = write("nocard.yaml", "extends: " + kSrc + "/config/bench.yaml\ndaq:\n  device: " +
                                                     (Daemon::dir() / "no-comedi0").string() + "\n");
    Daemon d("nocard-bench", {}, with(cfg));
    const int st = d.wait_exit();
    const std::string log = d.log_text();
    INFO(log);
    CHECK(code(st) == 2);
    CHECK_THAT(log, Catch::Contains("the DAQ card is missing: " + (Daemon::dir() / "no-comedi0").string() +
                                    " does not exist (" + cfg + ":3: daq.device)"));
    CHECK_THAT(log, Catch::Contains("To run on the simulated bench instead, set `daq.backend: sim` in " + cfg +
                                    ", or pass --backend sim"));
    CHECK(log.find("backend open") == std::string::npos);
    CHECK_FALSE(fs::exists(Daemon::dir() / "nocard-bench.sock.lock"));  // refused before the instance lock, too
}

TEST_CASE("config/bench.yaml as shipped, on a machine without /dev/comedi0: exit 2, the card is missing") {
    if (fs::exists("/dev/comedi0")) {
        WARN("skipped: this machine has /dev/comedi0");
        return;
    }
    Daemon d("nocard-shipped", {}, with(kSrc + "/config/bench.yaml"));
    const int st = d.wait_exit();
    INFO(d.log_text());
    CHECK(code(st) == 2);
    CHECK_THAT(d.log_text(), Catch::Contains("the DAQ card is missing: /dev/comedi0 does not exist (" + kSrc +
                                             "/config/bench.yaml:4: daq.device)"));
}

TEST_CASE("the bench config runs on the simulated bench: --backend sim, or daq.backend: sim, with paper-bump by default") {
    SECTION("--backend sim") {
        Daemon d("bench-sim-flag", {"--backend", "sim", "--set", "socket.group=\"\"", "--duration", "1"},
                 with(kSrc + "/config/bench.yaml"));
        const int st = d.wait_exit();
        INFO(d.log_text());
        CHECK(code(st) == 0);
        CHECK_THAT(d.log_text(), Catch::Contains("simulated bench: scenario paper-bump (" + kSrc +
                                                 "/config/scenarios/paper-bump.yaml)"));
        CHECK_THAT(d.log_text(), Catch::Contains("READY"));
    }
    SECTION("daq.backend: sim in a file extending bench.yaml") {
        const std::string cfg = write("bench-sim.yaml", "extends: " + kSrc +
                                                            "/config/bench.yaml\ndaq:\n  backend: sim\nsocket:\n  group: \"\"\n");
        Daemon d("bench-sim-file", {"--duration", "1"}, with(cfg));
        const int st = d.wait_exit();
        INFO(d.log_text());
        CHECK(code(st) == 0);
        CHECK_THAT(d.log_text(), Catch::Contains("sim backend open"));
        CHECK_THAT(d.log_text(), Catch::Contains("READY"));
    }
}

TEST_CASE("loop.priority above RLIMIT_RTPRIO without CAP_SYS_NICE: refused before the card, exit 2, naming file:line and LimitRTPRIO=") {
    const auto prefix = unprivileged(0);
    if (prefix.empty()) {
        WARN("skipped: cannot run the daemon without CAP_SYS_NICE under RLIMIT_RTPRIO 0 here");
        return;
    }
    // On the card (a device node that exists, so the missing-card check passes): any
    // ceiling below the priority is refused, 0 included.
    const std::string cfg = write("prio.yaml", "extends: " + kSrc + "/config/sim.yaml\nloop:\n  priority: 50\n");
    SECTION("refused") {
        Daemon d("prio-card", {"--backend", "comedi", "--set", "daq.device=/dev/null"}, with(cfg, prefix));
        const int st = d.wait_exit();
        const std::string log = d.log_text();
        INFO(log);
        CHECK(code(st) == 2);
        CHECK_THAT(log, Catch::Contains(cfg + ":3: loop.priority 50 is above this process's real-time priority "
                                              "ceiling: RLIMIT_RTPRIO is 0 (hard 0) and the process lacks CAP_SYS_NICE"));
        CHECK_THAT(log, Catch::Contains("the systemd unit's LimitRTPRIO= to 50 or more"));
        CHECK(log.find("/dev/null") == std::string::npos);  // the card was never opened
    }
    SECTION("--allow-degraded: a loud warning, then on to the card") {
        Daemon d("prio-degraded", {"--backend", "comedi", "--set", "daq.device=/dev/null", "--allow-degraded"},
                 with(cfg, prefix));
        const int st = d.wait_exit();
        const std::string log = d.log_text();
        INFO(log);
        CHECK_THAT(log, Catch::Contains("RUNNING DEGRADED (--allow-degraded): " + cfg + ":3: loop.priority 50 is above"));
        CHECK_THAT(log, Catch::Contains("cannot open /dev/null"));  // it went on, and /dev/null is no card
        CHECK(code(st) == 2);
    }
    SECTION("the simulated bench with no real-time grant at all (a desktop) warns and runs") {
        Daemon d("prio-desktop", {"--duration", "0.5"}, with(cfg, prefix));
        const int st = d.wait_exit();
        INFO(d.log_text());
        CHECK(code(st) == 0);
        CHECK_THAT(d.log_text(), Catch::Contains("real-time set-up: sched_fifo"));
    }
}

TEST_CASE("on the simulated bench a ceiling of 10 under loop.priority 50 is refused, and 60 lets it by") {
    const auto ten = unprivileged(10), sixty = unprivileged(60);
    if (ten.empty() || sixty.empty()) {
        WARN("skipped: RLIMIT_RTPRIO cannot be raised to 10 and 60 here (no CAP_SYS_RESOURCE and a lower hard limit)");
        return;
    }
    const std::string cfg = write("prio-sim.yaml", "extends: " + kSrc + "/config/sim.yaml\nloop:\n  priority: 50\n");
    {
        Daemon d("prio-sim10", {}, with(cfg, ten));
        const int st = d.wait_exit();
        INFO(d.log_text());
        CHECK(code(st) == 2);
        CHECK_THAT(d.log_text(), Catch::Contains(cfg + ":3: loop.priority 50 is above this process's real-time "
                                                       "priority ceiling: RLIMIT_RTPRIO is 10 (hard 10)"));
        CHECK_THAT(d.log_text(), Catch::Contains("lower loop.priority to 10 or less"));
    }
    Daemon d("prio-sim60", {"--duration", "0.5"}, with(cfg, sixty));
    const int st = d.wait_exit();
    INFO(d.log_text());
    CHECK(code(st) == 0);
    CHECK(d.log_text().find("is above") == std::string::npos);
    CHECK(d.log_text().find("sched_fifo") == std::string::npos);  // SCHED_FIFO 50 was granted
}

TEST_CASE("with CAP_SYS_NICE the ceiling does not apply: the priority check lets the card be opened") {
    if (!daemon::has_capability(CAP_SYS_NICE) || !succeeds({"/usr/bin/prlimit", "--rtprio=0", "/bin/true"})) {
        WARN("skipped: this process has no CAP_SYS_NICE");
        return;
    }
    Daemon d("prio-cap", {"--backend", "comedi", "--set", "daq.device=/dev/null", "--set", "loop.priority=50"},
             with(kSrc + "/config/sim.yaml", {"/usr/bin/prlimit", "--rtprio=0"}));
    const int st = d.wait_exit();
    INFO(d.log_text());
    CHECK(code(st) == 2);
    CHECK(d.log_text().find("is above") == std::string::npos);
    CHECK_THAT(d.log_text(), Catch::Contains("cannot open /dev/null"));
}

TEST_CASE("socket.group that does not exist, or that the process is not a member of: exit 2 before the DAQ") {
    SECTION("no such group") {
        Daemon d("nogroup", {"--set", "socket.group=no-such-group-suspd"});
        const int st = d.wait_exit();
        INFO(d.log_text());
        CHECK(code(st) == 2);
        CHECK_THAT(d.log_text(), Catch::Contains("(--set) socket.group \"no-such-group-suspd\": no such group"));
        CHECK(d.log_text().find("backend open") == std::string::npos);
    }
    SECTION("not a member") {
        // As nobody (root could chown to any group), naming group root.
        std::vector<std::string> prefix;
        if (::geteuid() == 0) prefix = {"/usr/bin/setpriv", "--reuid=65534", "--regid=65534", "--clear-groups"};
        else if (daemon::has_capability(CAP_CHOWN) || ::getegid() == 0) {
            WARN("skipped: this process may give a file to group root");
            return;
        }
        // nobody may not read the source tree (a clone under /root): give it a copy of the
        // configs and scenarios it needs, in the test's own directory.
        namespace fs = std::filesystem;
        const fs::path copy = Daemon::dir() / "config-copy";
        fs::remove_all(copy);
        fs::create_directories(copy);
        for (const char* f : {"bench.yaml", "sim.yaml"}) fs::copy_file(kSrc + "/config/" + f, copy / f);
        for (const char* d : {"gains", "scenarios"})
            fs::copy(kSrc + "/config/" + d, copy / d, fs::copy_options::recursive);
        const std::string cfg =
            write("group-root.yaml", "extends: " + (copy / "sim.yaml").string() + "\nsocket:\n  group: root\n");
        Daemon::Options o = with(cfg, prefix);
        o.env = {"SUSPD_CONFIG_DIR=" + copy.string()};
        Daemon d("notmember", {}, o);
        const int st = d.wait_exit();
        INFO(d.log_text());
        CHECK(code(st) == 2);
        CHECK_THAT(d.log_text(), Catch::Contains(cfg + ":3: socket.group \"root\": this process (user "));
        CHECK_THAT(d.log_text(), Catch::Contains("is not a member of group root") &&
                                     Catch::Contains("the unit's Group=root or SupplementaryGroups=root"));
        CHECK(d.log_text().find("backend open") == std::string::npos);
    }
}

TEST_CASE("exit statuses: every config error 2 with file:line, a run that fails at its end 3") {
    const std::string bad_gains = write("exit-bad-gains.yaml", "lambda: -1\n");
    struct Case {
        std::string name, config, expect;
    };
    const std::vector<Case> cases = {
        {"unknown key", write("exit-key.yaml", "extends: " + kSrc + "/config/sim.yaml\nloop:\n  priorty: 90\n"),
         "exit-key.yaml:3:3: loop.priorty: unknown key"},
        {"bad value", write("exit-value.yaml", "extends: " + kSrc + "/config/sim.yaml\nloop:\n  rate: 5\n"),
         "exit-value.yaml:3:9: loop.rate: 5 is out of range"},
        {"bad gains file",
         write("exit-gains.yaml", "extends: " + kSrc + "/config/sim.yaml\ngains_file: " + bad_gains + "\n"),
         "exit-bad-gains.yaml:1:9: lambda: -1 is out of range"},
        {"relative recording.dir", write("exit-dir.yaml", "extends: " + kSrc + "/config/sim.yaml\nrecording:\n  dir: recs\n"),
         "exit-dir.yaml:3:8: recording.dir: 'recs' is not an absolute path"},
        {"missing file", (Daemon::dir() / "no-such-config.yaml").string(), "no-such-config.yaml"},
    };
    for (const auto& c : cases) {
        Daemon d("exit-cfg", {}, with(c.config));
        const int st = d.wait_exit();
        INFO(c.name << ": " << d.log_text());
        CHECK(code(st) == 2);
        CHECK_THAT(d.log_text(), Catch::Contains(c.expect));
    }
    Daemon d("exit-run", {"--duration", "0.3", "--stats-json", (Daemon::dir() / "no-dir" / "s.json").string()});
    const int st = d.wait_exit();
    INFO(d.log_text());
    CHECK(code(st) == 3);
    CHECK_THAT(d.log_text(), Catch::Contains("cannot write"));
}

TEST_CASE("READY=1 comes once the control socket answers and the sensors are zeroed") {
    const auto notify = (Daemon::dir() / "notify.sock").string();
    fs::remove(notify);
    const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    REQUIRE(fd >= 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    REQUIRE(notify.size() < sizeof addr.sun_path);
    std::copy(notify.begin(), notify.end(), addr.sun_path);
    REQUIRE(::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0);
    Daemon::Options o;
    o.env = {"NOTIFY_SOCKET=" + notify};
    Daemon d("ready", {"--set", "channels.zero_samples=500"}, o);
    bool ready = false;
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!ready && std::chrono::steady_clock::now() < end) {
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, 100) != 1) continue;
        char buf[512];
        const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
        ready = n > 0 && std::string(buf, static_cast<std::size_t>(n)).find("READY=1") != std::string::npos;
    }
    ::close(fd);
    REQUIRE(ready);
    // At once: the socket accepts, and the loop takes `arm`, which it refuses while zeroing.
    daemon::ControlClient c((Daemon::dir() / "ready.sock").string(), std::chrono::seconds(5));
    const auto r = daemon::parse_reply(c.request(R"({"cmd":"arm"})"));
    INFO(r.error << "\n" << d.log_text());
    CHECK(r.ok);
    ::kill(d.pid, SIGTERM);
    CHECK(code(d.wait_exit()) == 0);
}
