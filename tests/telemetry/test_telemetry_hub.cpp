// The hub between the telemetry thread and the socket's subscribers: numbering, the ring
// of 256 lines, the gap a late reader is told of, the wake-up fd.
#include <catch2/catch.hpp>

#include <poll.h>

#include <string>
#include <vector>

#include "suspd/service/telemetry_hub.hpp"

using suspd::daemon::TelemetryHub;

namespace {
bool readable(int fd) {
    pollfd p{fd, POLLIN, 0};
    return ::poll(&p, 1, 0) == 1;
}
}  // namespace

TEST_CASE("the hub numbers lines from 1 and gives a reader what came after its seq", "[telemetry][hub]") {
    TelemetryHub hub({1000.0, 200.0, 20.0});
    CHECK(hub.info().rate_hz == 1000.0);
    CHECK(hub.last_seq() == 0);
    CHECK_FALSE(readable(hub.wake_fd()));
    CHECK(hub.publish("a") == 1);
    CHECK(hub.publish("b") == 2);
    CHECK(hub.publish("c") == 3);
    CHECK(readable(hub.wake_fd()));
    hub.drain_wake();
    CHECK_FALSE(readable(hub.wake_fd()));

    std::vector<std::string> out;
    CHECK(hub.lines_since(0, out) == 3);
    CHECK(out == std::vector<std::string>{"a", "b", "c"});
    CHECK(hub.lines_since(1, out) == 3);
    CHECK(out == std::vector<std::string>{"b", "c"});
    CHECK(hub.lines_since(3, out) == 3);
    CHECK(out.empty());
}

TEST_CASE("a reader that fell behind the ring gets a gap line first", "[telemetry][hub]") {
    TelemetryHub hub;
    for (int i = 1; i <= 300; ++i) hub.publish("line " + std::to_string(i));
    std::vector<std::string> out;
    CHECK(hub.lines_since(0, out) == 300);
    REQUIRE(out.size() == 1 + TelemetryHub::kRingLines);
    CHECK(out[0] == R"({"kind":"gap","lines":44})");
    CHECK(out[1] == "line 45");
    CHECK(out.back() == "line 300");

    std::vector<TelemetryHub::Line> lines;
    std::uint64_t missed = 0;
    CHECK(hub.since(40, lines, missed) == 300);
    CHECK(missed == 4);
    CHECK(lines.size() == 256);
    CHECK(hub.since(44, lines, missed) == 300);
    CHECK(missed == 0);
    CHECK(*lines.front() == "line 45");
    CHECK(hub.since(299, lines, missed) == 300);
    CHECK(lines.size() == 1);
}
