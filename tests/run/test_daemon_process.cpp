// The daemon as a process on the simulated bench: SIGTERM, SIGKILL and SIGHUP from
// outside, the recording and the stats checked afterwards.
#include "daemon_process.hpp"

using namespace suspd;
using namespace suspd::test_process;
namespace fs = std::filesystem;

TEST_CASE("SIGTERM mid-run: every tick recorded, a clean end, the safe voltage last, exit 0") {
    const auto rec = (Daemon::dir() / "term.rec").string();
    const auto stats = (Daemon::dir() / "term.json").string();
    fs::remove(rec);
    Daemon d("term", {"--arm", "smc-ndob", "--record", rec, "--stats-json", stats});
    REQUIRE(d.wait_log("READY"));
    REQUIRE(d.wait_log("IDLE -> ARMED"));
    std::this_thread::sleep_for(std::chrono::milliseconds(800));
    ::kill(d.pid, SIGTERM);
    const int st = d.wait_exit();
    INFO(d.log_text());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 0);

    const Read r = read_recording(rec);
    const auto j = read_json(stats);
    CHECK(r.status.tail == daemon::TailState::Clean);
    CHECK(j["exit_reason"] == "SIGTERM");
    // The recording holds every tick the loop ran, in order, none twice.
    REQUIRE(r.ticks.size() == j["ticks"].get<std::size_t>());
    for (std::size_t k = 0; k < r.ticks.size(); ++k) REQUIRE(r.ticks[k].tick == k);
    CHECK(j["drops"].get<std::uint64_t>() == 0);
    // It was armed and controlling, and its last output is the safe voltage (5 V, one DAC LSB).
    bool armed = false;
    for (const auto& t : r.ticks) armed = armed || t.state == daemon::LoopState::Armed;
    CHECK(armed);
    CHECK(r.ticks.back().state != daemon::LoopState::Armed);
    CHECK(r.ticks.back().u_out == Approx(5.0).margin(20.0 / 65535));
    CHECK(j["final_state"] == "IDLE");
    CHECK(j["latency_us"]["max"].get<double>() >= j["latency_us"]["p99"].get<double>());
}

TEST_CASE("a timed run (--duration) stops as SIGTERM would, after rate x duration slots") {
    const auto rec = (Daemon::dir() / "dur.rec").string();
    const auto stats = (Daemon::dir() / "dur.json").string();
    fs::remove(rec);
    Daemon d("dur", {"--arm", "passive", "--duration", "1.5", "--record", rec, "--stats-json", stats});
    const int st = d.wait_exit();
    INFO(d.log_text());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 0);
    const auto j = read_json(stats);
    // 1.5 s at 1 kHz: 1500 slots, each run or (on this non-real-time machine) skipped late.
    const auto ticks = j["ticks"].get<std::uint64_t>(), missed = j["missed_ticks"].get<std::uint64_t>();
    CHECK(ticks <= 1500);
    CHECK(ticks + missed >= 1500);
    CHECK(j["exit_reason"] == "duration");
    const Read r = read_recording(rec);
    CHECK(r.ticks.size() == ticks);
    CHECK(r.ticks.back().u_out == Approx(5.0).margin(20.0 / 65535));
}

TEST_CASE("SIGKILL leaves a recording readable up to its last complete block") {
    const auto rec = (Daemon::dir() / "kill.rec").string();
    fs::remove(rec);
    Daemon d("kill", {"--arm", "smc-ndob", "--record", rec});
    REQUIRE(d.wait_log("READY"));
    std::this_thread::sleep_for(std::chrono::milliseconds(1200));
    ::kill(d.pid, SIGKILL);
    const int st = d.wait_exit();
    REQUIRE(WIFSIGNALED(st));
    const Read r = read_recording(rec);
    // Whole blocks only (256 ticks each), consecutive from tick 0; a torn tail is reported, not read.
    REQUIRE(r.ticks.size() >= 256);
    for (std::size_t k = 0; k < r.ticks.size(); ++k) REQUIRE(r.ticks[k].tick == k);
    CHECK(r.status.tail != daemon::TailState::Corrupt);
}

TEST_CASE("SIGHUP reloads the gains at a recorded tick, and a bad file is rejected and changes nothing") {
    const auto gains = (Daemon::dir() / "hup-gains.yaml").string();
    const auto rec = (Daemon::dir() / "hup.rec").string();
    fs::remove(rec);
    std::ofstream(gains) << "lambda: 10\neta: 20\n";
    Daemon d("hup", {"--arm", "smc-ndob", "--record", rec, "--set", "gains_file=" + gains});
    REQUIRE(d.wait_log("IDLE -> ARMED"));
    std::ofstream(gains) << "lambda: 14\neta: 18\n";
    ::kill(d.pid, SIGHUP);
    REQUIRE(d.wait_log("SIGHUP: gains reloaded, in force from tick [0-9]+"));
    std::ofstream(gains) << "lambda: 14\neta: -1\n";
    ::kill(d.pid, SIGHUP);
    REQUIRE(d.wait_log("SIGHUP: gains rejected, old gains kept: .*hup-gains.yaml:2:6: eta: -1 is out of range"));
    ::kill(d.pid, SIGTERM);
    CHECK(WEXITSTATUS(d.wait_exit()) == 0);

    std::smatch m;
    const std::string text = d.log_text();
    REQUIRE(std::regex_search(text, m, std::regex("in force from tick ([0-9]+)")));
    const std::uint64_t tick = std::stoull(m[1]);
    const Read r = read_recording(rec);
    int changes = 0;
    for (const auto& e : r.events) {
        if (e.kind != daemon::EventKind::GainChange) continue;
        ++changes;
        CHECK(e.tick == tick);
        CHECK_THAT(std::string(daemon::event_text(e)), Catch::StartsWith("lambda=14 eta=18 "));
    }
    CHECK(changes == 1);  // the rejected reload left no trace but its log line
}

TEST_CASE("a missing card is a clear error, exit 2") {
    Daemon d("nocard", {"--backend", "comedi", "--set", "daq.device=/dev/comedi-nonexistent"});
    const int st = d.wait_exit();
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 2);
    CHECK_THAT(d.log_text(), Catch::Contains("the DAQ card is missing: /dev/comedi-nonexistent does not exist "
                                             "((--set) daq.device)"));
    CHECK_THAT(d.log_text(), Catch::Contains("pass --backend sim instead of --backend comedi"));
}

TEST_CASE("a config mistake is a clear error naming file:line:key, exit 2") {
    Daemon d("badcfg", {"--set", "loop.rate=5"});
    const int st = d.wait_exit();
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 2);
    CHECK_THAT(d.log_text(), Catch::Contains("loop.rate: 5 is out of range; allowed [10, 20000] Hz"));
}

namespace {
// Runs suspctl against a socket; returns exit code and what it printed.
std::pair<int, std::string> suspctl(const std::string& sock, std::vector<std::string> words) {
    const auto outp = (Daemon::dir() / "suspctl.out").string();
    std::vector<std::string> args = {SUSPCTL_BIN, "--socket", sock};
    args.insert(args.end(), words.begin(), words.end());
    const pid_t pid = spawn(std::move(args), outp);
    int st = 0;
    ::waitpid(pid, &st, 0);
    std::ifstream in(outp);
    std::stringstream s;
    s << in.rdbuf();
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, s.str()};
}
}  // namespace

TEST_CASE("suspctl drives the running daemon: status, disarm, controller, arm, gains, record") {
    const std::string sock = (Daemon::dir() / "ctl.sock").string();
    Daemon d("ctl", {"--set", "socket.path=" + sock, "--set", "recording.dir=" + Daemon::dir().string()});
    REQUIRE(d.wait_log("READY"));
    auto [rc, out] = suspctl(sock, {"status"});
    REQUIRE(rc == 0);
    auto st = nlohmann::json::parse(out);
    CHECK(st["state"] == "IDLE");  // no --arm: waits for an operator
    CHECK(st["controller"] == "smc-ndob");
    CHECK(st.contains("latency_us"));
    CHECK(st["gains"]["lambda"] == 10.0);

    CHECK(suspctl(sock, {"controller", "smc"}).first == 0);
    CHECK(suspctl(sock, {"arm"}).first == 0);
    auto refused = suspctl(sock, {"controller", "passive"});
    CHECK(refused.first == 1);
    CHECK_THAT(refused.second, Catch::Contains("IDLE only"));
    auto bad = suspctl(sock, {"gains", "set", "lambda=0"});
    CHECK(bad.first == 1);
    CHECK_THAT(bad.second, Catch::Contains("lambda: 0 is out of range; allowed (0, 200]"));
    CHECK(suspctl(sock, {"gains", "set", "lambda=12", "eta=15"}).first == 0);
    const std::string rec = (Daemon::dir() / "ctl.rec").string();
    fs::remove(rec);
    CHECK(suspctl(sock, {"record", "start", rec}).first == 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    CHECK(suspctl(sock, {"record", "stop"}).first == 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let a status snapshot catch up
    std::tie(rc, out) = suspctl(sock, {"status"});
    st = nlohmann::json::parse(out);
    CHECK(st["state"] == "ARMED");
    CHECK(st["controller"] == "smc");
    CHECK(st["gains"]["lambda"] == 12.0);
    CHECK(st["gains"]["eta"] == 15.0);
    ::kill(d.pid, SIGTERM);
    CHECK(WEXITSTATUS(d.wait_exit()) == 0);
    const Read r = read_recording(rec);
    CHECK(r.ticks.size() > 300);  // about half a second at 1 kHz
    CHECK(r.status.tail == daemon::TailState::Clean);
}

