// The subscribe stream over the real control socket: the reply then the hub's lines, the
// limits (eight subscribers, never evicted as idle, a backlog cap per subscriber with gap
// lines that account for every line lost, the read timeout), and the real loop's frames
// reaching a subscriber while a stalled one holds neither the loop nor other clients up.
#include <catch2/catch.hpp>

#include <atomic>
#include <memory>
#include <nlohmann/json.hpp>
#include <sys/socket.h>
#include <thread>

#include "fake_loop.hpp"
#include "sim_loop_rig.hpp"
#include "socket_helpers.hpp"
#include "suspd/config/metric_plant.hpp"
#include "suspd/protocol/control_protocol.hpp"
#include "suspd/realtime/tick_tee.hpp"
#include "suspd/service/control_socket.hpp"
#include "suspd/service/telemetry.hpp"
#include "suspd/service/telemetry_hub.hpp"

using namespace std::chrono_literals;
using nlohmann::json;
using suspd::daemon::ControlSocket;
using suspd::daemon::ControlSocketLimits;
using suspd::daemon::parse_reply;
using suspd::daemon::TelemetryHub;
using suspd::test::FakeLoop;
using suspd::test::RawConn;
using suspd::test::TempDir;

namespace {

const std::string kSubscribe = "{\"cmd\":\"subscribe\"}\n";
const std::string kStatus = "{\"cmd\":\"status\"}\n";

struct Served {
    TempDir dir;
    FakeLoop loop;
    TelemetryHub hub{{1000.0, 200.0, 20.0}};
    std::unique_ptr<ControlSocket> sock;
    explicit Served(ControlSocketLimits limits = {}, bool with_hub = true) {
        sock = std::make_unique<ControlSocket>(path(), loop, "", limits, with_hub ? &hub : nullptr);
        sock->start();
    }
    std::string path() const { return dir / "c.sock"; }
};

// Subscribes `c` and checks the reply.
void subscribe(RawConn& c) {
    REQUIRE(c.send_all(kSubscribe));
    const auto r = parse_reply(c.read_line());
    REQUIRE(r.ok);
    CHECK(r.data == json{{"stream", "telemetry"}, {"rate_hz", 1000.0}, {"points_hz", 200.0}, {"frame_hz", 20.0}});
}

std::string numbered(std::uint64_t seq, std::size_t pad) {
    return json{{"kind", "frame"}, {"seq", seq}, {"pad", std::string(pad, 'p')}}.dump();
}

// Follows a stream of numbered lines and gap lines: every seq must be the last one plus
// one plus the lines a gap line said were lost.
struct Accounting {
    std::uint64_t last = 0, pending = 0, gaps = 0, lines = 0;
    bool consistent = true;
    void see(const std::string& line) {
        const json j = json::parse(line);
        if (j["kind"] == "gap") {
            pending += j["lines"].get<std::uint64_t>();
            ++gaps;
            return;
        }
        const std::uint64_t seq = j["seq"];
        if (seq != last + 1 + pending) consistent = false;
        last = seq;
        pending = 0;
        ++lines;
    }
};

}  // namespace

TEST_CASE("a subscriber gets the reply, then the hub's lines verbatim, and nothing else", "[telemetry][socket]") {
    Served s;
    RawConn sub(s.path());
    subscribe(sub);
    s.hub.publish(R"({"kind":"frame","seq":1})");
    s.hub.publish(R"({"kind":"stats","seq":2})");
    CHECK(sub.read_line() == R"({"kind":"frame","seq":1})");
    CHECK(sub.read_line() == R"({"kind":"stats","seq":2})");
    // Requests after subscribe are read and discarded: no reply comes, the stream goes on.
    REQUIRE(sub.send_all(kStatus + "garbage\n" + std::string(100000, 'x')));
    s.hub.publish(R"({"kind":"frame","seq":3})");
    CHECK(sub.read_line() == R"({"kind":"frame","seq":3})");
    // Another client is served as ever.
    RawConn other(s.path());
    REQUIRE(other.send_all(kStatus));
    CHECK(parse_reply(other.read_line()).ok);
    CHECK(s.loop.calls() == std::vector<std::string>{"status"});
}

TEST_CASE("subscribe: refused with a reason when there is no stream, a field too many, or eight already", "[telemetry][socket]") {
    SECTION("no hub") {
        Served s({}, false);
        RawConn c(s.path());
        REQUIRE(c.send_all(kSubscribe));
        const auto r = parse_reply(c.read_line());
        CHECK_FALSE(r.ok);
        CHECK(r.error == "telemetry is not available here");
        REQUIRE(c.send_all(kStatus));  // still an ordinary client
        CHECK(parse_reply(c.read_line()).ok);
    }
    SECTION("a field") {
        Served s;
        RawConn c(s.path());
        REQUIRE(c.send_all("{\"cmd\":\"subscribe\",\"rate\":5}\n"));
        CHECK(parse_reply(c.read_line()).error == "unexpected field \"rate\" for cmd \"subscribe\"");
    }
    SECTION("eight at once") {
        Served s;
        std::vector<std::unique_ptr<RawConn>> subs;
        for (int i = 0; i < 8; ++i) {
            subs.push_back(std::make_unique<RawConn>(s.path()));
            subscribe(*subs.back());
        }
        RawConn ninth(s.path());
        REQUIRE(ninth.send_all(kSubscribe));
        CHECK(parse_reply(ninth.read_line()).error == "too many telemetry subscribers (8 at once); try again later");
        REQUIRE(ninth.send_all(kStatus));
        CHECK(parse_reply(ninth.read_line()).ok);
        subs.pop_back();  // one leaves: a place is free
        std::this_thread::sleep_for(50ms);
        RawConn again(s.path());
        subscribe(again);
        s.hub.publish("hello");
        CHECK(again.read_line() == "hello");
        for (auto& c : subs) CHECK(c->read_line() == "hello");
    }
}

TEST_CASE("subscribers count toward max_clients and are not evicted as idle", "[telemetry][socket]") {
    ControlSocketLimits lim;
    lim.max_clients = 2;
    lim.evict_idle_after = 10ms;
    lim.client_timeout = 300ms;
    Served s(lim);
    RawConn a(s.path()), b(s.path());
    subscribe(a);
    subscribe(b);
    std::this_thread::sleep_for(600ms);  // idle past the eviction age and the client timeout
    RawConn c(s.path());
    CHECK(parse_reply(c.read_line()).error == "too many control clients (2); try again");
    s.hub.publish("still here");
    CHECK(a.read_line() == "still here");
    CHECK(b.read_line() == "still here");
}

TEST_CASE("a stalled subscriber loses lines (each accounted by a gap line) and holds nobody up", "[telemetry][socket]") {
    ControlSocketLimits lim;
    lim.client_timeout = 5000ms;  // long enough for the stalled one to come back
    Served s(lim);
    RawConn stalled(s.path()), fast(s.path());
    subscribe(stalled);
    subscribe(fast);

    constexpr std::uint64_t kLines = 1500;  // 6 MB: far past the socket buffer and the 256 KiB cap
    std::atomic<bool> done{false}, stop_marks{false};
    Accounting fast_acc;
    // A reader follows until it has seen a line past the flood: every loss before it is told.
    auto follow = [](RawConn& c, Accounting& acc, int guard_ms) {
        while (acc.last <= kLines) {
            const std::string l = c.read_line(guard_ms);
            if (l == "<timeout>" || l == "<eof>") return false;
            acc.see(l);
        }
        return true;
    };
    bool fast_ok = false;
    std::thread reader([&] { fast_ok = follow(fast, fast_acc, 5000); });
    std::thread publisher([&] {
        std::uint64_t i = 1;
        for (; i <= kLines; ++i) {
            s.hub.publish(numbered(i, 4000));
            if (i % 4 == 0) std::this_thread::sleep_for(1ms);
        }
        done = true;
        // Then small marks, until both readers have seen one.
        for (; !stop_marks; ++i) {
            s.hub.publish(numbered(i, 10));
            std::this_thread::sleep_for(20ms);
        }
    });
    // Status is answered all along.
    RawConn other(s.path());
    int answered = 0;
    while (!done) {
        REQUIRE(other.send_all(kStatus));
        REQUIRE(parse_reply(other.read_line(2000)).ok);
        ++answered;
        std::this_thread::sleep_for(20ms);
    }
    // The stalled one reads at last: what was kept, with the losses accounted for.
    Accounting acc;
    const bool stalled_ok = follow(stalled, acc, 5000);
    reader.join();
    stop_marks = true;
    publisher.join();
    CHECK(answered >= 3);
    CHECK(fast_ok);
    CHECK(fast_acc.consistent);
    CHECK(stalled_ok);
    CHECK(acc.consistent);
    CHECK(acc.gaps >= 1);
    CHECK(acc.lines < kLines);
}

TEST_CASE("a subscriber that reads nothing for the client timeout is disconnected; an idle stream is not", "[telemetry][socket]") {
    ControlSocketLimits lim;
    lim.client_timeout = 300ms;
    Served s(lim);
    RawConn idle(s.path()), stalled(s.path());
    subscribe(idle);
    subscribe(stalled);
    std::this_thread::sleep_for(700ms);  // nothing published: waiting for the stream is not idling
    s.hub.publish("first");
    CHECK(idle.read_line() == "first");
    // Now flood: the stalled one never reads, so its bytes pile up and it is dropped.
    std::thread reader([&] {
        for (;;) {
            const std::string l = idle.read_line(2000);
            if (l == "<timeout>" || l == "<eof>" || l == "end") break;
        }
    });
    for (int i = 0; i < 200; ++i) {
        s.hub.publish(numbered(static_cast<std::uint64_t>(i), 16000));
        std::this_thread::sleep_for(5ms);
    }
    s.hub.publish("end");
    reader.join();
    std::string l = stalled.read_line(2000);
    CHECK(l == "first");
    while (l != "<eof>" && l != "<timeout>") l = stalled.read_line(2000);
    CHECK(l == "<eof>");
}

TEST_CASE("the real loop's frames reach a subscriber; a stalled one stops neither the loop nor status",
          "[telemetry][socket][loop]") {
    suspd::test::SimLoopRig rig(0);
    suspd::daemon::TelemetryOptions o;
    o.rate_hz = rig.cfg.loop.rate_hz;
    o.plant = suspd::config::metric_plant(rig.cfg, "sim");
    o.weighting = rig.cfg.metrics_weighting;
    TelemetryHub hub(suspd::daemon::Telemetry::stream_info(o));
    suspd::daemon::Telemetry telemetry(o, hub);
    suspd::daemon::TickTee tee(rig.recorder.get(), &telemetry);
    suspd::test::PacedFakeClock clock;
    suspd::daemon::RtLoopOptions lo;
    lo.rate_hz = rig.cfg.loop.rate_hz;
    lo.arm_when_ready = true;
    lo.fifo_priority = 0;
    lo.stack_prefault_kib = 64;
    rig.loop.reset();  // the rig's own loop never started: this one ticks into the tee
    suspd::daemon::RtLoop loop(*rig.pipe, &tee, clock, lo);

    TempDir dir;
    FakeLoop handler;
    ControlSocket sock(dir / "c.sock", handler, "", {}, &hub);
    sock.start();
    telemetry.start();
    loop.start();
    loop.go();

    RawConn sub(dir / "c.sock"), stalled(dir / "c.sock");
    REQUIRE(sub.send_all(kSubscribe));
    const auto reply = parse_reply(sub.read_line());
    REQUIRE(reply.ok);
    CHECK(reply.data["rate_hz"] == rig.cfg.loop.rate_hz);
    REQUIRE(stalled.send_all(kSubscribe));  // and never reads again
    int frames = 0, stats = 0;
    std::uint64_t last_tick = 0;
    while (frames < 200 || stats < 2) {
        const std::string l = sub.read_line();
        REQUIRE(l != "<timeout>");
        REQUIRE(l != "<eof>");
        const json j = json::parse(l);
        if (j["kind"] == "frame") {
            ++frames;
            CHECK(j["tick"].get<std::uint64_t>() > last_tick);
            last_tick = j["tick"];
            CHECK(j["t"].size() == 10);
            CHECK(j["acc"]["max"].size() == 10);
        } else if (j["kind"] == "stats") {
            ++stats;
            CHECK(j["latency_hist"]["counts"].size() == 15);
        }
    }
    const std::uint64_t t0 = loop.ticks();
    RawConn other(dir / "c.sock");
    REQUIRE(other.send_all(kStatus));
    CHECK(parse_reply(other.read_line()).ok);
    std::this_thread::sleep_for(200ms);
    CHECK(loop.ticks() > t0 + 500);  // the loop went on while one subscriber stalled

    loop.request_stop();
    loop.join();
    telemetry.stop();
    sock.stop();
}
