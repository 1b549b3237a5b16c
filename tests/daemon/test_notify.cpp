// sd_notify wrappers against a fake notification socket; the watchdog interval and
// the ping policy (only when the loop's tick counter moved).
#include <catch2/catch.hpp>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

#include "no_alloc.hpp"
#include "suspd/service/notify.hpp"
#include "temp_file.hpp"

using namespace suspd::daemon;

namespace {
constexpr std::int64_t kSec = 1'000'000'000;

// A datagram socket standing in for systemd's NOTIFY_SOCKET.
struct FakeNotifySocket {
    suspd::test::TempFile file{"notify"};
    int fd = -1;
    FakeNotifySocket() {
        fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
        sockaddr_un a{};
        a.sun_family = AF_UNIX;
        std::strncpy(a.sun_path, file.path.c_str(), sizeof a.sun_path - 1);
        REQUIRE(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
        ::setenv("NOTIFY_SOCKET", file.path.c_str(), 1);
    }
    ~FakeNotifySocket() {
        ::unsetenv("NOTIFY_SOCKET");
        ::close(fd);
    }
    std::string receive() {
        char buf[512];
        const ssize_t n = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT);
        return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
    }
};
}  // namespace

TEST_CASE("notify wrappers send the sd_notify assignments", "[notify]") {
    FakeNotifySocket s;
    REQUIRE(notify_ready() > 0);
    REQUIRE(s.receive() == "READY=1");
    REQUIRE(notify_status("armed,\nSMC-NDOB") > 0);
    REQUIRE(s.receive() == "STATUS=armed, SMC-NDOB");  // a newline would start a new assignment
    REQUIRE(notify_watchdog() > 0);
    REQUIRE(s.receive() == "WATCHDOG=1");
    REQUIRE(notify_stopping() > 0);
    REQUIRE(s.receive() == "STOPPING=1");
    REQUIRE(notify_ready_status("running") > 0);
    REQUIRE(s.receive() == "READY=1\nSTATUS=running");
}

TEST_CASE("without NOTIFY_SOCKET the wrappers do nothing and say so", "[notify]") {
    ::unsetenv("NOTIFY_SOCKET");
    REQUIRE(notify_ready() == 0);
    REQUIRE(notify_watchdog() == 0);
}

TEST_CASE("the ping interval is half of WATCHDOG_USEC, for this process only", "[notify]") {
    ::setenv("WATCHDOG_USEC", "2000000", 1);  // 2 s -> ping every 1 s
    ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
    REQUIRE(watchdog_ping_interval_ns() == 1 * kSec);
    ::setenv("WATCHDOG_PID", std::to_string(::getpid() + 1).c_str(), 1);  // meant for another process
    REQUIRE(watchdog_ping_interval_ns() == 0);
    ::unsetenv("WATCHDOG_PID");
    ::unsetenv("WATCHDOG_USEC");
    REQUIRE(watchdog_ping_interval_ns() == 0);
}

TEST_CASE("WatchdogPinger pings once per interval and only when the tick advanced", "[notify]") {
    WatchdogPinger p(1 * kSec, /*tick0=*/100, /*t0=*/0);
    REQUIRE(p.enabled());
    REQUIRE_FALSE(p.should_ping(150, kSec / 2));   // ticking, but only half an interval
    REQUIRE_FALSE(p.should_ping(100, 2 * kSec));   // due, but the loop has not moved: withheld
    REQUIRE(p.withheld() == 1);
    REQUIRE(p.should_ping(101, 2 * kSec));         // due and moved
    REQUIRE(p.last_ping_ns() == 2 * kSec);
    REQUIRE_FALSE(p.should_ping(500, 2 * kSec + kSec / 2));  // 0.5 s since the last ping
    REQUIRE(p.should_ping(501, 3 * kSec));
    REQUIRE_FALSE(p.should_ping(501, 10 * kSec));  // stuck loop: no ping however long we wait
    REQUIRE_FALSE(p.should_ping(501, 20 * kSec));
    REQUIRE(p.withheld() == 3);
    REQUIRE(p.should_ping(502, 20 * kSec));        // it moved again
    REQUIRE(p.pings() == 3);

    WatchdogPinger off(0);
    REQUIRE_FALSE(off.enabled());
    REQUIRE_FALSE(off.should_ping(1, 100 * kSec));

    suspd::test::NoAllocScope guard;
    for (std::uint64_t i = 0; i < 1000; ++i) (void)p.should_ping(600 + i, (21 + static_cast<std::int64_t>(i)) * kSec);
    REQUIRE(guard.allocations() == 0);
    REQUIRE(p.pings() == 1003);  // one per second, each with a new tick
}
