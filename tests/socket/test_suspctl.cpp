// suspctl, run as a subprocess (the built binary, SUSPCTL_PATH) against a real ControlSocket
// serving a FakeLoop: what it prints, where, and its exit code.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <fcntl.h>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>

#include <atomic>
#include <thread>

#include "fake_loop.hpp"
#include "socket_helpers.hpp"
#include "suspd/service/control_socket.hpp"
#include "suspd/service/telemetry_hub.hpp"

extern char** environ;

using nlohmann::json;
using suspd::daemon::ControlSocket;
using suspd::daemon::Reply;
using suspd::test::FakeLoop;
using suspd::test::TempDir;
using Calls = std::vector<std::string>;

namespace {

struct Run {
    int code = -1;
    std::string out;
    std::string err;
};

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// Runs suspctl with `args`; its environment is ours without SUSPD_SOCKET, plus `env`.
Run suspctl(const TempDir& dir, const std::vector<std::string>& args, const std::vector<std::string>& env = {}) {
    std::vector<std::string> argv_s = {SUSPCTL_PATH};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> env_s;
    for (char** e = environ; *e != nullptr; ++e)
        if (std::string(*e).rfind("SUSPD_SOCKET=", 0) != 0) env_s.emplace_back(*e);
    env_s.insert(env_s.end(), env.begin(), env.end());
    std::vector<char*> envp;
    for (auto& e : env_s) envp.push_back(e.data());
    envp.push_back(nullptr);

    const std::string out = dir / "stdout", err = dir / "stderr";
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&fa);
    REQUIRE(rc == 0);
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    REQUIRE(WIFEXITED(status));
    return Run{WEXITSTATUS(status), slurp(out), slurp(err)};
}

}  // namespace

TEST_CASE("suspctl prints the reply's data and exits 0", "[socket][suspctl]") {
    TempDir dir;
    FakeLoop loop;
    ControlSocket server(dir / "control.sock", loop);
    server.start();
    SECTION("status: the status object as pretty JSON (2-space indent)") {
        const Run r = suspctl(dir, {"--socket", server.path(), "status"});
        CHECK(r.code == 0);
        CHECK(r.out == FakeLoop::status_data().dump(2) + "\n");
        CHECK(r.err.empty());
        CHECK(loop.calls() == Calls{"status"});
    }
    SECTION("gains set: the keys reach the loop; the applied tick is printed") {
        loop.answer("gains_set", Reply{true, "", json{{"tick", 4242}}});
        const Run r = suspctl(dir, {"--socket", server.path(), "gains", "set", "lambda=12", "eta=15"});
        CHECK(r.code == 0);
        CHECK(r.out == "{\n  \"tick\": 4242\n}\n");
        CHECK(loop.calls() == Calls{"gains_set eta=15 lambda=12"});
    }
    SECTION("a reply without data prints ok") {
        CHECK(suspctl(dir, {"--socket", server.path(), "arm"}).out == "ok\n");
        CHECK(suspctl(dir, {"--socket", server.path(), "controller", "smc"}).code == 0);
        CHECK(suspctl(dir, {"--socket", server.path(), "gains", "load", "/g.yaml"}).code == 0);
        CHECK(suspctl(dir, {"--socket", server.path(), "record", "start", "run1.rec"}).code == 0);
        CHECK(suspctl(dir, {"--socket", server.path(), "record", "stop"}).code == 0);
        CHECK(loop.calls() ==
              Calls{"arm", "controller smc", "gains_load /g.yaml", "record_start run1.rec", "record_stop"});
    }
    SECTION("gains load FILE relative to the caller: the daemon gets the caller's absolute path") {
        CHECK(suspctl(dir, {"--socket", server.path(), "gains", "load", "tuned/../g.yaml"}).code == 0);
        const std::string want = (std::filesystem::current_path() / "g.yaml").string();
        CHECK(loop.calls() == Calls{"gains_load " + want});
    }
    SECTION("experiment start: a NAME goes as it is, a path absolute (the caller's directory)") {
        CHECK(suspctl(dir, {"--socket", server.path(), "experiment", "start", "paper-exp-bump"}).code == 0);
        CHECK(suspctl(dir, {"--socket", server.path(), "experiment", "start", "mine/../exp.yaml"}).code == 0);
        CHECK(suspctl(dir, {"--socket", server.path(), "experiment", "start", "exp.yml"}).code == 0);
        CHECK(suspctl(dir, {"--socket", server.path(), "experiment", "start", "/srv/e.yaml"}).code == 0);
        CHECK(suspctl(dir, {"--socket", server.path(), "experiment", "stop"}).code == 0);
        const auto cwd = std::filesystem::current_path();
        CHECK(loop.calls() == Calls{"experiment_start paper-exp-bump", "experiment_start " + (cwd / "exp.yaml").string(),
                                    "experiment_start " + (cwd / "exp.yml").string(), "experiment_start /srv/e.yaml",
                                    "experiment_stop"});
    }
    SECTION("status: a running experiment in a line on stderr, the JSON on stdout as it came") {
        json data = FakeLoop::status_data();
        data["experiment"] = {{"active", true},      {"name", "paper-exp-bump"}, {"segment", 2},
                              {"segments", 3},       {"rep", 1},                 {"controller", "smc"},
                              {"phase", "window"},   {"phase_progress", 0.25},   {"progress", 0.456},
                              {"end", nullptr},      {"report", {{"state", "pending"}}}};
        loop.answer("status", Reply{true, "", data});
        const Run r = suspctl(dir, {"--socket", server.path(), "status"});
        CHECK(r.code == 0);
        CHECK(json::parse(r.out) == data);
        CHECK(r.err == "experiment paper-exp-bump: segment 2/3, rep 1, smc, window 25%; progress 46%\n");
    }
    SECTION("status: an ended experiment says how, and where its report is") {
        json data = FakeLoop::status_data();
        data["experiment"] = {{"active", false},
                              {"name", "e1"},
                              {"end", {{"reason", "fault"}, {"fault", "road_following"}, {"segment", 2}}},
                              {"report", {{"state", "done"}, {"files", {"/r/e1.txt", "/r/e1.png"}}}}};
        loop.answer("status", Reply{true, "", data});
        const Run r = suspctl(dir, {"--socket", server.path(), "status"});
        CHECK(r.code == 0);
        CHECK(r.err == "experiment e1 ended: fault (road_following) at segment 2; report done\n  /r/e1.txt\n  /r/e1.png\n");
        data["experiment"]["report"] = {{"state", "failed"}, {"error", "no window in the recording"}};
        loop.answer("status", Reply{true, "", data});
        CHECK(suspctl(dir, {"--socket", server.path(), "status"}).err ==
              "experiment e1 ended: fault (road_following) at segment 2; report failed: no window in the recording\n");
    }
    SECTION("status: a finished experiment without a report, and daemon data of surprising types") {
        json data = FakeLoop::status_data();
        data["experiment"] = {{"active", false}, {"name", "e2"}, {"end", {{"reason", "done"}, {"segment", 3}}},
                              {"report", {{"state", "none"}}}};
        loop.answer("status", Reply{true, "", data});
        CHECK(suspctl(dir, {"--socket", server.path(), "status"}).err == "experiment e2 ended: done; report none\n");
        data["experiment"] = {{"active", true}, {"name", 5}, {"segment", "x"}, {"phase_progress", nullptr}};
        loop.answer("status", Reply{true, "", data});
        const Run r = suspctl(dir, {"--socket", server.path(), "status"});
        CHECK(r.code == 0);
        CHECK(r.err == "experiment 5: segment x/?, rep ?, ?, ? ?%; progress ?%\n");
    }
    SECTION("status: no experiment run, nothing on stderr") {
        json data = FakeLoop::status_data();
        data["experiment"] = {{"active", false}, {"name", nullptr}, {"end", nullptr}};
        loop.answer("status", Reply{true, "", data});
        const Run r = suspctl(dir, {"--socket", server.path(), "status"});
        CHECK(r.code == 0);
        CHECK(r.err.empty());
    }
    SECTION("SUSPD_SOCKET names the socket when --socket is not given") {
        const Run r = suspctl(dir, {"disarm"}, {"SUSPD_SOCKET=" + server.path()});
        CHECK(r.code == 0);
        CHECK(loop.calls() == Calls{"disarm"});
    }
}

TEST_CASE("suspctl exits 1 on a refused request, with the reason on stderr", "[socket][suspctl]") {
    TempDir dir;
    FakeLoop loop;
    ControlSocket server(dir / "control.sock", loop);
    server.start();
    loop.answer("arm", Reply{false, "fault latched (over-pressure); reset first", nullptr});
    const Run r = suspctl(dir, {"--socket", server.path(), "arm"});
    CHECK(r.code == 1);
    CHECK(r.out.empty());
    CHECK(r.err == "suspctl: arm refused: fault latched (over-pressure); reset first\n");

    loop.answer("experiment_start", Reply{false, "experiment x: it starts from IDLE (now ARMED): disarm first", nullptr});
    const Run e = suspctl(dir, {"--socket", server.path(), "experiment", "start", "x"});
    CHECK(e.code == 1);
    CHECK(e.err == "suspctl: experiment_start refused: experiment x: it starts from IDLE (now ARMED): disarm first\n");

    loop.throw_on("gains_set", "gains.lambda: 0 is out of range [0.1, 1000]");
    const Run g = suspctl(dir, {"--socket", server.path(), "gains", "set", "lambda=0"});
    CHECK(g.code == 1);
    CHECK(g.err == "suspctl: gains_set refused: gains.lambda: 0 is out of range [0.1, 1000]\n");
}

TEST_CASE("suspctl exits 2 on usage errors and when it cannot reach the daemon", "[socket][suspctl]") {
    TempDir dir;
    SECTION("no daemon: the message names the path") {
        const Run r = suspctl(dir, {"--socket", dir / "none.sock", "status"});
        CHECK(r.code == 2);
        CHECK(r.err == "suspctl: cannot connect to " + dir / "none.sock" +
                           ": No such file or directory (suspd may not be running)\n");
    }
    SECTION("usage errors are caught before connecting") {
        CHECK(suspctl(dir, {"--socket", dir / "none.sock"}).code == 2);                        // no command
        CHECK(suspctl(dir, {"--socket", dir / "none.sock", "fly"}).code == 2);                 // unknown command
        CHECK(suspctl(dir, {"--socket", dir / "none.sock", "controller"}).code == 2);          // NAME missing
        CHECK(suspctl(dir, {"--socket", dir / "none.sock", "gains", "frob"}).code == 2);       // bad subcommand
        CHECK(suspctl(dir, {"--socket", dir / "none.sock", "experiment"}).code == 2);          // start or stop missing
        CHECK(suspctl(dir, {"--socket", dir / "none.sock", "experiment", "start"}).code == 2); // FILE missing
        CHECK(suspctl(dir, {"--socket", dir / "none.sock", "experiment", "stop", "x"}).code == 2);
        const Run r = suspctl(dir, {"--socket", dir / "none.sock", "gains", "set", "lambda"});
        CHECK(r.code == 2);
        CHECK(r.err == "suspctl: \"gains set\": \"lambda\" is not KEY=VALUE\n");
    }
    SECTION("a daemon that never answers: a timeout, not a hang") {
        // A listener that never accepts: connect() completes into the backlog, the reply never comes.
        const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
        sockaddr_un addr{};
        addr.sun_family = AF_UNIX;
        (dir / "mute.sock").copy(addr.sun_path, sizeof(addr.sun_path) - 1);
        REQUIRE(::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) == 0);
        REQUIRE(::listen(fd, 4) == 0);
        const Run r = suspctl(dir, {"--socket", dir / "mute.sock", "--timeout", "100", "status"});
        ::close(fd);
        CHECK(r.code == 2);
        CHECK(r.err == "suspctl: no reply from " + dir / "mute.sock" + " within 100 ms (suspd may be busy or stuck)\n");
    }
    SECTION("--help is not an error") {
        const Run r = suspctl(dir, {"--help"});
        CHECK(r.code == 0);
        CHECK(r.out.find("gains") != std::string::npos);
    }
}

TEST_CASE("suspctl watch prints the telemetry stream's lines", "[socket][suspctl]") {
    TempDir dir;
    FakeLoop loop;
    SECTION("--count N: N lines as the daemon sent them, then exit 0") {
        suspd::daemon::TelemetryHub hub({1000.0, 200.0, 20.0});
        ControlSocket server(dir / "control.sock", loop, "", {}, &hub);
        server.start();
        std::atomic<bool> stop{false};
        std::thread publisher([&] {  // suspctl subscribes at some point: keep the lines coming
            for (int i = 1; !stop; ++i) {
                hub.publish(json{{"kind", "frame"}, {"n", i}}.dump());
                std::this_thread::sleep_for(std::chrono::milliseconds(5));
            }
        });
        const Run r = suspctl(dir, {"--socket", server.path(), "watch", "--count", "3"});
        stop = true;
        publisher.join();
        CHECK(r.code == 0);
        CHECK(r.err.empty());
        std::istringstream lines(r.out);
        std::string l;
        int n = 0, first = -1;
        while (std::getline(lines, l)) {
            const json j = json::parse(l);
            CHECK(j["kind"] == "frame");
            if (first < 0) first = j["n"];
            CHECK(j["n"] == first + n);
            ++n;
        }
        CHECK(n == 3);
    }
    SECTION("no telemetry: refused, exit 1") {
        ControlSocket server(dir / "control.sock", loop);
        server.start();
        const Run r = suspctl(dir, {"--socket", server.path(), "watch"});
        CHECK(r.code == 1);
        CHECK(r.err == "suspctl: watch refused: telemetry is not available here\n");
    }
}
