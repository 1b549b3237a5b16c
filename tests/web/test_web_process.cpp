// `suspd web` as a process, in front of a fake control socket: it refuses a config with the
// page off, serves the page and the daemon's status, forwards a command with its via, and
// stops cleanly on SIGTERM.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "daemon_process.hpp"
#include "fake_daemon.hpp"
#include "socket_helpers.hpp"
#include "web_test_util.hpp"

using namespace std::chrono_literals;
using nlohmann::json;

namespace {

using suspd::test_process::spawn;

int wait_exit(pid_t pid, std::chrono::milliseconds limit) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    int st = 0;
    while (::waitpid(pid, &st, WNOHANG) == 0) {
        if (std::chrono::steady_clock::now() > deadline) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &st, 0);
            return -1;
        }
        std::this_thread::sleep_for(20ms);
    }
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}


int free_port() {
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a));
    socklen_t len = sizeof(a);
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    ::close(fd);
    return ntohs(a.sin_port);
}

// Kills the process when the test leaves early (a failed REQUIRE), so none outlives it.
struct Reaper {
    pid_t pid;
    ~Reaper() {
        if (pid > 0 && ::kill(pid, 0) == 0 && ::waitpid(pid, nullptr, WNOHANG) == 0) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, nullptr, 0);
        }
    }
};

const std::string kSim = std::string(SUSPD_SOURCE_DIR) + "/config/sim.yaml";

// GET / until `suspd web` answers (it starts in well under a second; 10 s under load).
std::shared_ptr<httplib::Response> wait_for_page(int port) {
    httplib::Client cli("127.0.0.1", port);
    for (int i = 0; i < 200; ++i) {
        if (auto r = cli.Get("/")) return std::make_shared<httplib::Response>(*r);
        std::this_thread::sleep_for(50ms);
    }
    return nullptr;
}

}  // namespace

TEST_CASE("web/process: web.listen empty means the page is off (exit 2)") {
    suspd::test::TempDir d;
    const std::string log = d / "web.log";
    const pid_t pid = spawn({SUSPD_BIN, "web", "--config", kSim, "--set", "web.listen="}, log);
    CHECK(wait_exit(pid, 10000ms) == 2);
    CHECK_THAT(read_text(log), Catch::Contains("web.listen is not set in " + kSim +
                                           ": the web page is off; set web.listen: 127.0.0.1:8080"));

    const pid_t bad = spawn({SUSPD_BIN, "web", "--config", kSim, "--set", "web.listen=0.0.0.0:8080"}, log);
    CHECK(wait_exit(bad, 10000ms) == 2);
    CHECK_THAT(read_text(log), Catch::Contains("set web.token_file too"));

    std::ofstream(d / "token") << "0123456789abcdef0123\n";
    ::chmod((d / "token").c_str(), 0644);
    const pid_t open = spawn({SUSPD_BIN, "web", "--config", kSim, "--set", "web.listen=0.0.0.0:8080", "--set",
                              "web.token_file=" + (d / "token")},
                             log);
    CHECK(wait_exit(open, 10000ms) == 2);
    CHECK_THAT(read_text(log), Catch::Contains("chmod 600"));
}

TEST_CASE("web/process: suspd web serves the page and the daemon, and stops on SIGTERM") {
    suspd::test::TempDir d;
    const std::string sock = d / "ctl.sock";
    suspd::test::FakeDaemon fake(sock);
    const int port = free_port();
    const std::string log = d / "web.log";
    const pid_t pid = spawn({SUSPD_BIN, "web", "--config", kSim, "--set", "socket.path=" + sock, "--set",
                             "web.listen=127.0.0.1:" + std::to_string(port)},
                            log);
    Reaper reap{pid};
    httplib::Client cli("127.0.0.1", port);
    const auto page = wait_for_page(port);
    REQUIRE(page);
    CHECK(page->status == 200);
    CHECK_THAT(read_text(log), Catch::Contains("serving http://127.0.0.1:" + std::to_string(port) + "/"));

    auto st = cli.Get("/api/status");
    REQUIRE(st);
    CHECK(st->status == 200);
    CHECK(json::parse(st->body)["state"] == "IDLE");

    auto cmd = cli.Post("/api/command", {{"X-Suspd-Request", "1"}}, R"({"cmd":"arm"})", "application/json");
    REQUIRE(cmd);
    CHECK(cmd->status == 200);
    REQUIRE(fake.commands().size() == 1);
    CHECK_THAT(json::parse(fake.commands()[0])["via"].get<std::string>(), Catch::StartsWith("web 127.0.0.1:"));

    const std::string events = suspd::test::read_events(port, [](const std::string& t) {
        return suspd::test::count(t, "event: frame\n") >= 5;
    }, 10000ms);
    CHECK(suspd::test::count(events, "event: frame\n") >= 5);

    ::kill(pid, SIGTERM);
    CHECK(wait_exit(pid, 10000ms) == 0);
    CHECK_THAT(read_text(log), Catch::Contains("SIGTERM: stopping"));
}

TEST_CASE("web/process: suspd web in front of the real daemon on the simulated bench") {
    suspd::test::TempDir d;
    const std::string sock = d / "ctl.sock";
    const pid_t daemon = spawn({SUSPD_BIN, "run", "--backend", "sim", "--config", kSim, "--set", "socket.path=" + sock,
                                "--set", "recording.dir=" + d.path()},
                               d / "run.log");
    Reaper reap_daemon{daemon};
    const int port = free_port();
    const pid_t web = spawn({SUSPD_BIN, "web", "--config", kSim, "--set", "socket.path=" + sock, "--set",
                             "web.listen=127.0.0.1:" + std::to_string(port)},
                            d / "web.log");
    Reaper reap_web{web};
    REQUIRE(wait_for_page(port));
    // The daemon's own frames and stats, relayed (its READY comes after zeroing, ~0.5 s).
    const std::string events = suspd::test::read_events(port, [](const std::string& t) {
        return suspd::test::count(t, "event: frame\n") >= 3 && t.find("event: stats\n") != std::string::npos &&
               t.find("event: status\n") != std::string::npos;
    }, 20000ms);
    CHECK(suspd::test::count(events, "event: frame\ndata: {\"kind\":\"frame\"") >= 3);
    CHECK_THAT(events, Catch::Contains("event: stats\ndata: {\"kind\":\"stats\""));
    CHECK_THAT(events, Catch::Contains("\"connected\":true"));

    httplib::Client cli("127.0.0.1", port);
    auto ok = cli.Post("/api/command", {{"X-Suspd-Request", "1"}}, R"({"cmd":"gains_set","values":{"lambda":"12"}})",
                       "application/json");
    REQUIRE(ok);
    CHECK(ok->status == 200);
    const json reply = json::parse(ok->body);
    CHECK(reply["ok"] == true);
    CHECK(reply["data"]["tick"].is_number());
    auto bad = cli.Post("/api/command", {{"X-Suspd-Request", "1"}}, R"({"cmd":"gains_set","values":{"lambda":"-1"}})",
                        "application/json");
    REQUIRE(bad);
    CHECK(bad->status == 200);  // the daemon's refusal, relayed as its reply
    CHECK(json::parse(bad->body)["ok"] == false);
    CHECK_THAT(json::parse(bad->body)["error"].get<std::string>(), Catch::Contains("lambda"));
    auto st = cli.Get("/api/status");
    REQUIRE(st);
    CHECK(st->status == 200);
    CHECK(json::parse(st->body)["gains"]["lambda"] == 12.0);

    ::kill(web, SIGTERM);
    CHECK(wait_exit(web, 10000ms) == 0);
    ::kill(daemon, SIGTERM);
    CHECK(wait_exit(daemon, 10000ms) == 0);
}
