// The safety promises of the daemon as a process: a stall, a second instance, a crash of
// the loop thread, hostile socket requests, safe-output after a bad edit, the supervisor on
// the card. Each is a row of the README's safety table.
#include "daemon_process.hpp"

using namespace suspd;
using namespace suspd::test_process;
namespace fs = std::filesystem;

TEST_CASE("SIGSTOP for 1.5 s while ARMED latches FAULT (stall), and --duration still means wall time") {
    const auto stats = (Daemon::dir() / "stop.json").string();
    Daemon d("stop", {"--arm", "smc-ndob", "--duration", "4", "--stats-json", stats});
    REQUIRE(d.wait_log("IDLE -> ARMED"));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ::kill(d.pid, SIGSTOP);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    ::kill(d.pid, SIGCONT);
    const int st = d.wait_exit();
    INFO(d.log_text());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 0);
    const auto j = read_json(stats);
    CHECK(j["final_state"] == "FAULT");
    CHECK(j["last_fault"]["cause"] == "stall");
    CHECK(j["missed_ticks"].get<std::uint64_t>() >= 1400);       // the frozen slots were skipped,
    CHECK(j["ticks"].get<std::uint64_t>() <= 4000 - 1400);       // not run late
    CHECK(d.log_text().find("FAULT at tick") != std::string::npos);
}

TEST_CASE("a second daemon for the same bench is refused before it opens the DAQ, and the first runs on") {
    const auto rec = (Daemon::dir() / "first.rec").string();
    fs::remove(rec);
    Daemon first("single", {"--arm", "passive", "--record", rec});
    REQUIRE(first.wait_log("READY"));
    Daemon second("single2", {"--set", "socket.path=" + (Daemon::dir() / "single.sock").string()});
    const int st = second.wait_exit();
    INFO(second.log_text());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 2);
    CHECK_THAT(second.log_text(), Catch::Contains("another suspd (pid " + std::to_string(first.pid) + ")"));
    CHECK(second.log_text().find("backend open") == std::string::npos);  // it never touched the DAQ
    ::kill(first.pid, SIGTERM);
    CHECK(WEXITSTATUS(first.wait_exit()) == 0);
    const Read r = read_recording(rec);
    for (std::size_t k = 0; k < r.ticks.size(); ++k) REQUIRE(r.ticks[k].tick == k);
    CHECK(r.status.tail == daemon::TailState::Clean);
}

TEST_CASE("the loop thread dying of SIGSEGV while ARMED leaves the valve at its safe voltage") {
    const auto rec = (Daemon::dir() / "crash.rec").string();
    fs::remove(rec);
    Daemon d("crash", {"--arm", "smc-ndob", "--record", rec, "--set",
                       "sim.scenario=" + std::string(SUSPD_SOURCE_DIR) + "/tests/run/data/crash-scenario.yaml"});
    const int st = d.wait_exit();
    INFO(d.log_text());
    // It died of the real cause (re-raised), after the handler wrote the valve safe.
    REQUIRE(WIFSIGNALED(st));
    CHECK(WTERMSIG(st) == SIGSEGV);
    CHECK_THAT(d.log_text(), Catch::Contains("suspd: SIGSEGV: valve written to its safe voltage"));
    // It was armed and driving the valve when it died (the recording has it, up to a block).
    const Read r = read_recording(rec);
    bool armed = false;
    for (const auto& t : r.ticks) armed = armed || t.state == daemon::LoopState::Armed;
    CHECK(armed);
}

TEST_CASE("hostile requests end nothing: a FIFO as gains file, an empty key, a self-referencing alias") {
    Daemon d("hostile", {"--duration", "6"});
    REQUIRE(d.wait_log("READY"));
    const auto fifo = (Daemon::dir() / "gains.fifo").string();
    fs::remove(fifo);
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    daemon::ControlClient c((Daemon::dir() / "hostile.sock").string(), std::chrono::seconds(5));
    auto reply = [&](const std::string& line) { return daemon::parse_reply(c.request(line)); };
    const auto f = reply(R"({"cmd":"gains_load","file":")" + fifo + R"("})");
    CHECK_FALSE(f.ok);
    CHECK_THAT(f.error, Catch::Contains("is not a regular file"));
    CHECK(reply(R"({"cmd":"status"})").ok);
    CHECK_FALSE(reply(R"({"cmd":"gains_set","values":{"":0}})").ok);
    CHECK_FALSE(reply(R"({"cmd":"gains_set","values":{"":"0"}})").ok);
    CHECK_FALSE(reply(R"({"cmd":"gains_set","values":{"a":"&a [*a]"}})").ok);
    CHECK(reply(R"({"cmd":"status"})").ok);
    const int st = d.wait_exit();  // at the end of --duration: nothing hung
    INFO(d.log_text());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 0);
}

TEST_CASE("suspd safe-output needs only the valve's part of the config, and refuses while a daemon runs") {
    const auto dir = Daemon::dir();
    // A bench config whose gains are invalid (as after a bad edit while the daemon ran).
    std::ofstream(dir / "bad-gains.yaml") << "lambda: -1\n";
    std::ofstream(dir / "bench-bad.yaml") << "extends: " << SUSPD_SOURCE_DIR << "/config/bench.yaml\n"
                                          << "gains_file: " << (dir / "bad-gains.yaml").string() << "\n"
                                          << "daq:\n  device: " << (dir / "no-such-comedi").string() << "\n"
                                          << "socket:\n  path: " << (dir / "bad.sock").string() << "\n";
    const auto log = (dir / "safe-bad.log").string();
    const pid_t pid = spawn({SUSPD_BIN, "safe-output", "--config", (dir / "bench-bad.yaml").string()}, log);
    int st = 0;
    REQUIRE(::waitpid(pid, &st, 0) == pid);
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    INFO(text);
    // It went for the device (absent here: the card is missing, exit 2 as for `suspd run`)
    // instead of stopping at lambda.
    CHECK(text.find("lambda") == std::string::npos);
    CHECK_THAT(text, Catch::Contains("the DAQ card is missing: " + (dir / "no-such-comedi").string() +
                                     " does not exist (daq.device, " + (dir / "bench-bad.yaml").string() +
                                     "); nothing was written"));
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 2);
    // A node that is there but is no card: the write itself failed, exit 3.
    std::ofstream(dir / "bench-null.yaml") << "extends: " << SUSPD_SOURCE_DIR << "/config/bench.yaml\n"
                                           << "daq:\n  device: /dev/null\n"
                                           << "socket:\n  path: " << (dir / "null.sock").string() << "\n";
    const pid_t p0 = spawn({SUSPD_BIN, "safe-output", "--config", (dir / "bench-null.yaml").string()}, log);
    REQUIRE(::waitpid(p0, &st, 0) == p0);
    INFO(read_text(log));
    CHECK_THAT(read_text(log), Catch::Contains("cannot open /dev/null"));
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 3);

    // While a daemon holds the bench it keeps the valve safe itself: safe-output refuses.
    Daemon d("safe-running", {});
    REQUIRE(d.wait_log("READY"));
    std::ofstream(dir / "sim-running.yaml") << "extends: " << SUSPD_SOURCE_DIR << "/config/sim.yaml\n"
                                            << "socket:\n  path: " << (dir / "safe-running.sock").string() << "\n";
    const auto log2 = (dir / "safe-running-out.log").string();
    const pid_t p2 = spawn({SUSPD_BIN, "safe-output", "--config", (dir / "sim-running.yaml").string()}, log2);
    REQUIRE(::waitpid(p2, &st, 0) == p2);
    std::ifstream in2(log2);
    const std::string text2((std::istreambuf_iterator<char>(in2)), std::istreambuf_iterator<char>());
    INFO(text2);
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 2);
    CHECK_THAT(text2, Catch::Contains("suspd (pid " + std::to_string(d.pid) + ") is running"));
    ::kill(d.pid, SIGTERM);
    CHECK(WEXITSTATUS(d.wait_exit()) == 0);
}

TEST_CASE("on the card the supervisor cannot be switched off, and the refusal comes before the card is opened") {
    const auto log = (Daemon::dir() / "nosup.log").string();
    const pid_t pid = spawn({SUSPD_BIN, "run", "--config", std::string(SUSPD_SOURCE_DIR) + "/config/bench.yaml", "--set",
                             "supervisor.enabled=false", "--set",
                             "socket.path=" + (Daemon::dir() / "nosup.sock").string()},
                            log);
    int st = 0;
    REQUIRE(::waitpid(pid, &st, 0) == pid);
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    INFO(text);
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 2);
    CHECK_THAT(text, Catch::Contains("supervisor.enabled: false is refused on the card"));
    CHECK(text.find("/dev/comedi0") == std::string::npos);  // the card was never opened
}
