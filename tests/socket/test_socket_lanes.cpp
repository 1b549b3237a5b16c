// The socket's thread never waits for slow work: status is answered while a file request
// or a stalled loop holds a lane, disarm overtakes queued loop commands, dawdling clients
// lose their slots, and every request names its peer.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <thread>

#include "fake_loop.hpp"
#include "socket_helpers.hpp"
#include "suspd/protocol/control_client.hpp"
#include "suspd/protocol/control_protocol.hpp"
#include "suspd/service/control_socket.hpp"

using namespace std::chrono_literals;
using suspd::daemon::ControlClient;
using suspd::daemon::ControlSocket;
using suspd::daemon::ControlSocketLimits;
using suspd::daemon::parse_reply;
using suspd::test::FakeLoop;
using suspd::test::RawConn;
using suspd::test::TempDir;
using Calls = std::vector<std::string>;

TEST_CASE("status and disarm are answered while a slow file request is in progress", "[socket][lanes]") {
    TempDir dir;
    FakeLoop loop;
    loop.delay("gains_load", 1500ms);  // a FIFO, a slow disk
    ControlSocket server(dir / "control.sock", loop);
    server.start();
    RawConn slow(server.path());
    REQUIRE(slow.send_all(R"({"cmd":"gains_load","file":"/slow.yaml"})" "\n"));
    ControlClient other(server.path(), 5s);
    CHECK(parse_reply(other.request(R"({"cmd":"status"})")).ok);
    CHECK(parse_reply(other.request(R"({"cmd":"disarm"})")).ok);
    // Both answered, and the slow request has still not finished: nothing waited for it.
    CHECK(slow.read_line(0) == "<timeout>");
    CHECK(loop.calls() == Calls{"status", "disarm"});
    CHECK(parse_reply(slow.read_line()).ok);  // it does finish
}

TEST_CASE("a disarm overtakes loop commands queued before it", "[socket][lanes]") {
    TempDir dir;
    FakeLoop loop;
    loop.delay("arm", 500ms);  // a stalled loop answers slowly
    ControlSocket server(dir / "control.sock", loop);
    server.start();
    RawConn a(server.path()), b(server.path()), c(server.path());
    REQUIRE(a.send_all(R"({"cmd":"arm"})" "\n"));
    std::this_thread::sleep_for(100ms);  // a's arm is being worked on
    REQUIRE(b.send_all(R"({"cmd":"arm"})" "\n"));
    std::this_thread::sleep_for(100ms);  // b's arm is queued
    REQUIRE(c.send_all(R"({"cmd":"disarm"})" "\n"));
    for (RawConn* r : {&a, &b, &c}) CHECK(parse_reply(r->read_line()).ok);
    CHECK(loop.calls() == Calls{"arm", "disarm", "arm"});
}

TEST_CASE("a client trickling a line byte by byte loses its slot client_timeout after the line began",
          "[socket][lanes]") {
    TempDir dir;
    FakeLoop loop;
    ControlSocketLimits limits;
    limits.client_timeout = 300ms;
    ControlSocket server(dir / "control.sock", loop, "", limits);
    server.start();
    RawConn trickle(server.path());
    const std::string line = R"({"cmd":"status"})";
    std::string got = "<timeout>";
    for (char ch : line) {  // one byte every 100 ms: each byte alone is well inside the timeout
        if (!trickle.send_all(std::string(1, ch))) break;
        std::this_thread::sleep_for(100ms);
        got = trickle.read_line(0);
        if (got != "<timeout>") break;
    }
    CHECK_THAT(got, Catch::Contains("timed out waiting for the end of the request line"));
    CHECK(loop.calls().empty());
}

TEST_CASE("when every slot is taken, the longest-idle client is closed to admit a new one", "[socket][lanes]") {
    TempDir dir;
    FakeLoop loop;
    ControlSocketLimits limits;
    limits.max_clients = 2;
    limits.evict_idle_after = 50ms;
    ControlSocket server(dir / "control.sock", loop, "", limits);
    server.start();
    RawConn idle1(server.path());
    std::this_thread::sleep_for(20ms);
    RawConn idle2(server.path());
    std::this_thread::sleep_for(100ms);
    ControlClient fresh(server.path(), 2s);
    CHECK(parse_reply(fresh.request(R"({"cmd":"status"})")).ok);
    CHECK_THAT(idle1.read_line(), Catch::Contains("closed to make room for a new client"));
    CHECK(idle2.read_line(0) == "<timeout>");  // still connected
}

TEST_CASE("every request carries its peer's uid and pid", "[socket][lanes]") {
    TempDir dir;
    FakeLoop loop;
    ControlSocket server(dir / "control.sock", loop);
    server.start();
    ControlClient c(server.path(), 2s);
    REQUIRE(parse_reply(c.request(R"({"cmd":"arm"})")).ok);
    CHECK(loop.last_origin() == "uid " + std::to_string(::getuid()) + " pid " + std::to_string(::getpid()));
}
