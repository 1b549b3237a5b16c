// The recorder thread: everything accepted reaches the file, drops are counted, push()
// is allocation-free, recordings start and stop under a running producer.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "no_alloc.hpp"
#include "suspd/recording/recorder.hpp"
#include "temp_file.hpp"

using namespace suspd::daemon;
using suspd::test::TempFile;

namespace {
struct Contents {
    std::vector<TickRecord> ticks;
    std::vector<EventRecord> events;
    ReadStatus status;
};
Contents read_back(const std::string& path) {
    Contents c;
    RecordingReader r;
    REQUIRE(r.open(path));
    c.status = r.for_each([&](const TickRecord& t) { c.ticks.push_back(t); },
                          [&](const EventRecord& e) { c.events.push_back(e); });
    return c;
}
TickRecord tick(std::uint64_t i) {
    TickRecord t;
    t.tick = i;
    t.u_out = 0.5 * static_cast<double>(i);
    return t;
}
}  // namespace

TEST_CASE("Recorder::stop drains every accepted tick and event into the file", "[recorder]") {
    TempFile f("drain");
    Recorder::Options o;
    o.tick_capacity = 1u << 14;  // more than K: the queue can never be full, so none may drop
    o.block_ticks = 64;
    Recorder rec(o);
    REQUIRE(rec.start(f.path, R"({"rate_hz":1000})"));
    REQUIRE(rec.recording());
    constexpr std::uint64_t kK = 10'000;
    for (std::uint64_t i = 0; i < kK; ++i) {
        REQUIRE(rec.push(tick(i)));
        if (i % 2500 == 0) REQUIRE(rec.push_event(make_event(i, EventKind::StateChange, "armed")));
    }
    const RecordingSummary s = rec.stop();
    REQUIRE_FALSE(rec.recording());
    REQUIRE(s.ok);
    REQUIRE(s.path == f.path);
    REQUIRE(s.ticks == kK);
    REQUIRE(s.tick_drops == 0);
    REQUIRE(rec.records_written() == kK);
    // 4 pushed events (ticks 0, 2500, 5000, 7500) + record start + record stop.
    REQUIRE(s.events == 6);

    const Contents c = read_back(f.path);
    REQUIRE(c.status.tail == TailState::Clean);
    REQUIRE(c.ticks.size() == kK);
    for (std::uint64_t i = 0; i < kK; ++i) {
        REQUIRE(c.ticks[i].tick == i);
        REQUIRE(c.ticks[i].u_out == 0.5 * static_cast<double>(i));
    }
    REQUIRE(c.events.size() == 6);
    REQUIRE(c.events.front().kind == EventKind::RecordStart);  // noted at the first tick, before it
    REQUIRE(c.events.front().tick == 0);
    REQUIRE(c.events.back().kind == EventKind::RecordStop);
    REQUIRE(c.events.back().tick == kK - 1);
    REQUIRE(event_text(c.events.back()) == "record stop: 10000 ticks, 0 tick drops, 0 event drops");
}

TEST_CASE("Recorder counts the ticks a full queue refuses", "[recorder]") {
    TempFile f("drops");
    Recorder::Options o;
    o.tick_capacity = 8;
    o.hold_writer = true;  // the writer pops nothing until stop(): the queue fills deterministically
    Recorder rec(o);
    REQUIRE(rec.start(f.path, "{}"));
    for (std::uint64_t i = 0; i < 8; ++i) REQUIRE(rec.push(tick(i)));
    for (std::uint64_t i = 8; i < 13; ++i) REQUIRE_FALSE(rec.push(tick(i)));  // 5 refused
    REQUIRE(rec.drops() == 5);
    REQUIRE(rec.queued_approx() == 8);
    const RecordingSummary s = rec.stop();
    REQUIRE(s.tick_drops == 5);
    REQUIRE(s.ticks == 8);
    const Contents c = read_back(f.path);
    REQUIRE(c.ticks.size() == 8);
    REQUIRE(c.ticks.back().tick == 7);  // the first 8 were kept, the later 5 dropped
    REQUIRE(event_text(c.events.back()) == "record stop: 8 ticks, 5 tick drops, 0 event drops");
}

TEST_CASE("Recorder::push allocates nothing", "[recorder][noalloc]") {
    TempFile f("noalloc");
    Recorder::Options o;
    o.tick_capacity = 256;
    o.hold_writer = true;  // keep the writer thread idle: the guard counts every thread's allocations
    Recorder rec(o);
    REQUIRE(rec.start(f.path, "{}"));
    const EventRecord e = make_event(1, EventKind::Fault, "deflection");
    {
        suspd::test::NoAllocScope guard;
        for (std::uint64_t i = 0; i < 200; ++i) (void)rec.push(tick(i));
        (void)rec.push_event(e);
        REQUIRE(guard.allocations() == 0);
    }
    REQUIRE(rec.stop().ticks == 200);
}

TEST_CASE("Recorder ignores ticks while idle and can record again", "[recorder]") {
    TempFile a("first"), b("second");
    Recorder rec;
    REQUIRE(rec.push(tick(0)));  // not recording: not wanted, not a drop
    REQUIRE(rec.drops() == 0);
    REQUIRE(rec.stop().ticks == 0);  // stop while idle is harmless

    REQUIRE(rec.start(a.path, "{}"));
    REQUIRE_FALSE(rec.start(b.path, "{}"));
    REQUIRE(rec.last_error() == "already recording to " + a.path);
    for (std::uint64_t i = 1; i <= 3; ++i) REQUIRE(rec.push(tick(i)));
    REQUIRE(rec.stop().ticks == 3);
    REQUIRE(rec.push(tick(4)));  // idle again

    REQUIRE(rec.start(b.path, "{}"));
    for (std::uint64_t i = 5; i <= 6; ++i) REQUIRE(rec.push(tick(i)));
    REQUIRE(rec.stop().ticks == 2);

    const Contents ca = read_back(a.path), cb = read_back(b.path);
    REQUIRE(ca.ticks.size() == 3);
    REQUIRE(ca.ticks.front().tick == 1);
    REQUIRE(cb.ticks.size() == 2);
    REQUIRE(cb.ticks.front().tick == 5);  // tick 4 (pushed while idle) went nowhere
}

TEST_CASE("Recorder::start reports a file it cannot create", "[recorder]") {
    Recorder rec;
    REQUIRE_FALSE(rec.start("/nonexistent-dir-suspd/x.rec", "{}"));
    REQUIRE_FALSE(rec.recording());
    REQUIRE(rec.last_error().find("/nonexistent-dir-suspd/x.rec: open") == 0);
}
