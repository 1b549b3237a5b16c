// The control socket for real: a server in a temporary directory serving a FakeLoop, and
// clients (the real ControlClient, or a raw one that sends any bytes). What is asserted is
// the protocol's behaviour and the file system's state, never a duration: the poll guards
// in RawConn only keep a broken server from hanging the test.
#include <catch2/catch.hpp>

#include <atomic>
#include <fstream>
#include <grp.h>
#include <sys/stat.h>
#include <thread>

#include "fake_loop.hpp"
#include "socket_helpers.hpp"
#include "suspd/protocol/control_protocol.hpp"
#include "suspd/service/control_socket.hpp"
#include "suspd/protocol/control_client.hpp"

using namespace std::chrono_literals;
using nlohmann::json;
using suspd::daemon::ControlClient;
using suspd::daemon::ControlClientError;
using suspd::daemon::ControlSocket;
using suspd::daemon::ControlSocketLimits;
using suspd::daemon::parse_reply;
using suspd::test::FakeLoop;
using suspd::test::RawConn;
using suspd::test::TempDir;
using Calls = std::vector<std::string>;

namespace {

bool exists(const std::string& path) {
    struct stat st {};
    return ::lstat(path.c_str(), &st) == 0;
}

std::string error_of(const std::string& reply_line) {
    const auto r = parse_reply(reply_line);
    CHECK_FALSE(r.ok);
    return r.error;
}

// The message start() throws, or "" if it did not throw.
std::string start_error(ControlSocket& s) {
    try {
        s.start();
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return {};
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("the socket serves several requests on one connection, in order", "[socket][server]") {
    TempDir dir;
    FakeLoop loop;
    ControlSocket server(dir / "control.sock", loop);
    server.start();
    ControlClient client(server.path(), 2s);
    CHECK(parse_reply(client.request(R"({"cmd":"status"})")).data == FakeLoop::status_data());
    CHECK(parse_reply(client.request(R"({"cmd":"arm"})")).ok);
    CHECK(parse_reply(client.request(R"({"cmd":"controller","name":"smc"})")).ok);
    CHECK(loop.calls() == Calls{"status", "arm", "controller smc"});

    SECTION("pipelined requests (three in one write) get three replies in order") {
        RawConn raw(server.path());
        loop.answer("reset", suspd::daemon::Reply{false, "no fault to reset", nullptr});
        REQUIRE(raw.send_all("{\"cmd\":\"disarm\"}\n{\"cmd\":\"reset\"}\r\n{\"cmd\":\"record_stop\"}\n"));
        CHECK(raw.read_line() == R"({"data":null,"ok":true})");
        CHECK(raw.read_line() == R"({"error":"no fault to reset","ok":false})");
        CHECK(raw.read_line() == R"({"data":null,"ok":true})");
        CHECK(loop.calls() == Calls{"status", "arm", "controller smc", "disarm", "reset", "record_stop"});
    }
}

TEST_CASE("the socket file has mode 0660, and the group when one is named", "[socket][server]") {
    TempDir dir;
    FakeLoop loop;
    SECTION("no group: the daemon's own") {
        ControlSocket server(dir / "control.sock", loop);
        server.start();
        struct stat st {};
        REQUIRE(::lstat(server.path().c_str(), &st) == 0);
        CHECK(S_ISSOCK(st.st_mode));
        CHECK((st.st_mode & 07777) == 0660);
        CHECK_FALSE(exists(server.path() + ".new"));  // the temporary bind name is gone
    }
    SECTION("a group by name: our primary group, which chown(2) always allows") {
        const group* g = ::getgrgid(::getgid());
        REQUIRE(g != nullptr);
        ControlSocket server(dir / "control.sock", loop, g->gr_name);
        server.start();
        struct stat st {};
        REQUIRE(::lstat(server.path().c_str(), &st) == 0);
        CHECK(st.st_gid == ::getgid());
        CHECK((st.st_mode & 07777) == 0660);
    }
    SECTION("an unknown group: start() says so and leaves nothing behind") {
        ControlSocket server(dir / "control.sock", loop, "no-such-group-suspd");
        CHECK(start_error(server) == "control socket " + dir / "control.sock" + ": no such group \"no-such-group-suspd\"");
        CHECK_FALSE(exists(server.path()));
        CHECK_FALSE(server.running());
    }
}

TEST_CASE("two clients at once are both served", "[socket][server]") {
    TempDir dir;
    FakeLoop loop;
    ControlSocket server(dir / "control.sock", loop);
    server.start();
    ControlClient a(server.path(), 2s);
    ControlClient b(server.path(), 2s);
    CHECK(parse_reply(a.request(R"({"cmd":"gains_set","values":{"lambda":"12"}})")).ok);
    CHECK(parse_reply(b.request(R"({"cmd":"gains_set","values":{"eta":"15"}})")).ok);
    CHECK(parse_reply(a.request(R"({"cmd":"status"})")).data["tick"] == 123456);
    CHECK(parse_reply(b.request(R"({"cmd":"status"})")).data["tick"] == 123456);
    CHECK(loop.calls() == Calls{"gains_set lambda=12", "gains_set eta=15", "status", "status"});

    SECTION("requests from several threads at once are all answered") {
        // Catch2 assertions are not thread-safe: the workers count, the test thread checks.
        std::atomic<int> answered{0};
        auto worker = [&] {
            try {
                ControlClient c(server.path(), 5s);
                for (int i = 0; i < 20; ++i)
                    if (parse_reply(c.request(R"({"cmd":"arm"})")).ok) ++answered;
            } catch (const std::exception&) {
            }
        };
        std::thread t1(worker), t2(worker), t3(worker);
        t1.join();
        t2.join();
        t3.join();
        CHECK(answered == 3 * 20);
        CHECK(loop.calls().size() == 4 + 3 * 20);  // 4 above, then 20 arms from each of 3 threads
    }
}

TEST_CASE("bad bytes get an error reply and the server keeps serving", "[socket][server]") {
    TempDir dir;
    FakeLoop loop;
    ControlSocket server(dir / "control.sock", loop);
    server.start();
    const std::string eg = ": expected one JSON object per line, e.g. {\"cmd\":\"status\"}";

    SECTION("garbage bytes: an error, and the same connection still works") {
        RawConn raw(server.path());
        REQUIRE(raw.send_all(std::string("\0\xff\x01 garbage\n", 12)));
        CHECK(error_of(raw.read_line()) == "malformed JSON at byte 1" + eg);
        REQUIRE(raw.send_all("{\"cmd\":\"status\"}\n"));
        CHECK(parse_reply(raw.read_line()).data == FakeLoop::status_data());
    }
    SECTION("a line of exactly the limit (65536 bytes) is read, and refused as JSON only") {
        RawConn raw(server.path());
        REQUIRE(raw.send_all(std::string(65536, 'a') + "\n"));
        CHECK(error_of(raw.read_line()) == "malformed JSON at byte 1" + eg);
        REQUIRE(raw.send_all("{\"cmd\":\"arm\"}\n"));
        CHECK(parse_reply(raw.read_line()).ok);
    }
    SECTION("an oversize line (65537 bytes, no newline yet): an error, then the connection is closed") {
        RawConn raw(server.path());
        raw.send_all(std::string(65537, '{'));  // the server may hang up before taking it all
        CHECK(error_of(raw.read_line()) == "request line longer than 65536 bytes; closing the connection");
        CHECK(raw.read_line() == "<eof>");
        // ... and the server goes on serving others.
        ControlClient next(server.path(), 2s);
        CHECK(parse_reply(next.request(R"({"cmd":"status"})")).ok);
    }
    SECTION("a client that hangs up mid-line does no harm") {
        {
            RawConn raw(server.path());
            raw.send_all("{\"cmd\":\"ar");
        }
        ControlClient next(server.path(), 2s);
        CHECK(parse_reply(next.request(R"({"cmd":"disarm"})")).ok);
        CHECK(loop.calls() == Calls{"disarm"});
    }
}

TEST_CASE("a silent or stalled client does not block others", "[socket][server]") {
    TempDir dir;
    FakeLoop loop;
    SECTION("connected, sent nothing, or half a line: others are served meanwhile") {
        ControlSocket server(dir / "control.sock", loop);  // default timeout (10 s): both stay connected
        server.start();
        RawConn silent(server.path());
        RawConn half(server.path());
        REQUIRE(half.send_all("{\"cmd\":\"sta"));
        ControlClient other(server.path(), 2s);
        CHECK(parse_reply(other.request(R"({"cmd":"status"})")).ok);
        CHECK(parse_reply(other.request(R"({"cmd":"arm"})")).ok);
        // The half line is still pending on its own connection; finishing it gets its reply.
        REQUIRE(half.send_all("tus\"}\n"));
        CHECK(parse_reply(half.read_line()).data == FakeLoop::status_data());
        CHECK(loop.calls() == Calls{"status", "arm", "status"});
    }
    SECTION("past the receive timeout, a stalled half line is refused and the client dropped") {
        ControlSocketLimits limits;
        limits.client_timeout = 50ms;
        ControlSocket server(dir / "control.sock", loop, "", limits);
        server.start();
        RawConn stalled(server.path());
        REQUIRE(stalled.send_all("{\"cmd\":"));
        CHECK(error_of(stalled.read_line()) == "timed out waiting for the end of the request line; closing the connection");
        CHECK(stalled.read_line() == "<eof>");
        RawConn silent(server.path());
        CHECK(silent.read_line() == "<eof>");  // nothing pending: just closed
        CHECK(loop.calls().empty());
    }
}

TEST_CASE("more clients than the limit are told so and closed", "[socket][server]") {
    TempDir dir;
    FakeLoop loop;
    ControlSocketLimits limits;
    limits.max_clients = 2;
    ControlSocket server(dir / "control.sock", loop, "", limits);
    server.start();
    ControlClient a(server.path(), 2s);
    ControlClient b(server.path(), 2s);
    REQUIRE(parse_reply(a.request(R"({"cmd":"status"})")).ok);  // both accepted before the third comes
    REQUIRE(parse_reply(b.request(R"({"cmd":"status"})")).ok);
    RawConn third(server.path());
    CHECK(error_of(third.read_line()) == "too many control clients (2); try again");
    CHECK(third.read_line() == "<eof>");
    CHECK(parse_reply(a.request(R"({"cmd":"arm"})")).ok);
}

TEST_CASE("start() prepares the path, and stop() removes the socket", "[socket][server]") {
    TempDir dir;
    FakeLoop loop;
    SECTION("stop() removes the file; the socket then refuses connections") {
        ControlSocket server(dir / "control.sock", loop);
        server.start();
        CHECK(server.running());
        CHECK(exists(server.path()));
        server.stop();
        CHECK_FALSE(server.running());
        CHECK_FALSE(exists(server.path()));
        CHECK_THROWS_AS(ControlClient(server.path(), 1s), ControlClientError);
        server.stop();  // idempotent
    }
    SECTION("the destructor stops too") {
        { ControlSocket server(dir / "control.sock", loop); server.start(); }
        CHECK_FALSE(exists(dir / "control.sock"));
    }
    SECTION("a missing parent directory is created") {
        ControlSocket server(dir / "run/suspd/control.sock", loop);
        server.start();
        ControlClient c(server.path(), 2s);
        CHECK(parse_reply(c.request(R"({"cmd":"status"})")).ok);
    }
    SECTION("a stale socket file (its server died) is replaced") {
        {
            // A socket bound and closed without unlink: what a killed daemon leaves behind.
            const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
            sockaddr_un addr{};
            addr.sun_family = AF_UNIX;
            (dir / "control.sock").copy(addr.sun_path, sizeof(addr.sun_path) - 1);
            REQUIRE(::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) == 0);
            ::close(fd);
        }
        REQUIRE(exists(dir / "control.sock"));
        ControlSocket server(dir / "control.sock", loop);
        server.start();
        ControlClient c(server.path(), 2s);
        CHECK(parse_reply(c.request(R"({"cmd":"status"})")).ok);
    }
    SECTION("a live socket (another daemon) is not stolen") {
        ControlSocket first(dir / "control.sock", loop);
        first.start();
        ControlSocket second(dir / "control.sock", loop);
        CHECK(start_error(second) ==
              "control socket " + dir / "control.sock" + " is in use by another process (is suspd already running?)");
        ControlClient c(first.path(), 2s);  // the first still serves
        CHECK(parse_reply(c.request(R"({"cmd":"status"})")).ok);
        second.stop();  // must not remove the first's socket
        CHECK(exists(first.path()));
    }
    SECTION("a file that is not a socket is never clobbered") {
        std::ofstream(dir / "control.sock") << "precious\n";
        ControlSocket server(dir / "control.sock", loop);
        CHECK(start_error(server) == "control socket " + dir / "control.sock" + ": refusing to replace " +
                                         dir / "control.sock" + ", which exists and is not a socket");
        std::ifstream in(dir / "control.sock");
        std::string text;
        std::getline(in, text);
        CHECK(text == "precious");
    }
    SECTION("errors name the path and the errno text") {
        std::ofstream(dir / "file") << "x";
        ControlSocket server(dir / "file/control.sock", loop);  // parent is a regular file
        const std::string msg = start_error(server);
        CHECK(contains(msg, "control socket " + dir / "file/control.sock" + ": cannot create directory " + dir / "file"));
        ControlSocket too_long(dir / std::string(120, 'x'), loop);
        CHECK(start_error(too_long) == "control socket path \"" + dir / std::string(120, 'x') +
                                           "\" is empty or too long (at most 103 bytes)");
    }
}

TEST_CASE("a relay's \"via\" reaches the recorded origin after the peer's credentials", "[socket][server]") {
    TempDir dir;
    FakeLoop loop;
    ControlSocket server(dir / "control.sock", loop);
    server.start();
    RawConn relay(server.path());
    REQUIRE(relay.send_all(R"({"cmd":"gains_set","values":{"lambda":"12"},"via":"web 127.0.0.1:51234"})" "\n"));
    CHECK(parse_reply(relay.read_line()).ok);
    const std::string me = "uid " + std::to_string(::getuid()) + " pid " + std::to_string(::getpid());
    CHECK(loop.last_origin() == me + " via web 127.0.0.1:51234");
    REQUIRE(relay.send_all(R"({"cmd":"arm","via":"bad\u0001"})" "\n"));
    CHECK(error_of(relay.read_line()) == "field \"via\" of cmd \"arm\" must not contain control characters");
    CHECK(loop.calls() == Calls{"gains_set lambda=12"});
}

TEST_CASE("a socket built without telemetry refuses subscribe and keeps serving", "[socket][server]") {
    TempDir dir;
    FakeLoop loop;
    ControlSocket server(dir / "control.sock", loop);
    server.start();
    RawConn c(server.path());
    REQUIRE(c.send_all("{\"cmd\":\"subscribe\"}\n{\"cmd\":\"status\"}\n"));
    CHECK(error_of(c.read_line()) == "telemetry is not available here");
    CHECK(parse_reply(c.read_line()).ok);
}
