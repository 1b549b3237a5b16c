// The recorder on a failing disk: health() counts what was lost, the recording itself
// notes the outage, later blocks still land; fdatasync at sync_interval on an injected
// clock (syncs counted through the writer's seam, nothing measured by wall clock).
#include <catch2/catch.hpp>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "suspd/recording/recorder.hpp"
#include "temp_file.hpp"

using namespace suspd::daemon;
using suspd::test::TempFile;
using namespace std::chrono_literals;

namespace {

TickRecord tick(std::uint64_t i) {
    TickRecord t;
    t.tick = i;
    return t;
}

// Waits (without judging how long it took) until the writer thread has done something;
// the bound only keeps a broken build from hanging.
void wait_until(const std::function<bool()>& done) {
    for (int i = 0; i < 20000 && !done(); ++i) std::this_thread::sleep_for(1ms);
    REQUIRE(done());
}

// A clock that moves only when the test says so.
struct ManualClock {
    std::atomic<std::int64_t> ms{0};
    std::function<std::chrono::steady_clock::time_point()> fn() {
        return [this] { return std::chrono::steady_clock::time_point(std::chrono::milliseconds(ms.load())); };
    }
};

struct Contents {
    std::vector<std::uint64_t> ticks;
    std::vector<EventRecord> events;
    ReadStatus status;
};
Contents read_back(const std::string& path) {
    Contents c;
    RecordingReader r;
    REQUIRE(r.open(path));
    c.status = r.for_each([&](const TickRecord& t) { c.ticks.push_back(t.tick); },
                          [&](const EventRecord& e) { c.events.push_back(e); });
    return c;
}

}  // namespace

TEST_CASE("Recorder on a disk that fills and recovers: counts, notes the outage, keeps recording",
          "[recorder][disk]") {
    TempFile f("outage");
    std::atomic<bool> full{false};
    ManualClock clock;  // frozen: no timed flush or sync interferes
    Recorder::Options o;
    o.block_ticks = 16;
    o.idle_sleep = 1ms;
    o.clock = clock.fn();
    o.io.write = [&](int fd, const void* p, std::size_t n) -> ssize_t {
        if (!full.load()) return ::write(fd, p, n);
        errno = ENOSPC;
        return -1;
    };
    Recorder rec(o);
    REQUIRE(rec.start(f.path, "{}"));
    REQUIRE(rec.health().write_errors == 0);
    std::uint64_t next = 0;
    auto push_block = [&] {
        for (int k = 0; k < 16; ++k) REQUIRE(rec.push(tick(next++)));
    };
    for (int b = 0; b < 4; ++b) push_block();  // ticks 0..63 land
    wait_until([&] { return rec.records_written() == 64; });

    full = true;
    for (std::uint64_t b = 1; b <= 3; ++b) {  // ticks 64..111: one block at a time, each refused
        push_block();
        wait_until([&] { return rec.write_errors() == b; });
    }
    const RecorderHealth during = rec.health();
    REQUIRE(during.failing);
    REQUIRE(during.lost_blocks == 3);
    REQUIRE(during.lost_ticks == 48);
    REQUIRE(during.first_error == f.path + ": write: No space left on device");
    REQUIRE(rec.lost_ticks() == 48);
    REQUIRE(rec.recording());  // the recorder goes on

    full = false;
    for (int b = 0; b < 3; ++b) push_block();  // ticks 112..159 land again
    wait_until([&] { return rec.records_written() == 112; });
    wait_until([&] { return !rec.health().failing; });
    const RecordingSummary s = rec.stop();
    REQUIRE_FALSE(s.ok);
    REQUIRE(s.error == f.path + ": write: No space left on device");
    REQUIRE(s.ticks == 112);
    REQUIRE(s.write_errors == 3);
    REQUIRE(s.lost_blocks == 3);
    REQUIRE(s.lost_ticks == 48);
    const RecorderHealth after = rec.health();
    REQUIRE(after.write_errors == 3);
    REQUIRE(after.lost_ticks == 48);
    REQUIRE_FALSE(after.failing);
    REQUIRE(after.last_sync_ok);

    const Contents c = read_back(f.path);
    REQUIRE(c.status.tail == TailState::Clean);
    REQUIRE(c.status.gaps.empty());
    REQUIRE(c.ticks.size() == 112);
    REQUIRE(c.ticks[63] == 63);
    REQUIRE(c.ticks[64] == 112);  // 64..111 were refused by the disk
    REQUIRE(c.ticks.back() == 159);
    REQUIRE(c.events.size() == 4);
    REQUIRE(c.events[0].kind == EventKind::RecordStart);
    REQUIRE(c.events[1].kind == EventKind::Note);
    REQUIRE(event_text(c.events[1]) == "recording: write failed: No space left on device; 1 block (16 ticks) lost");
    REQUIRE(c.events[1].tick == 79);
    REQUIRE(c.events[2].kind == EventKind::Note);
    REQUIRE(event_text(c.events[2]) ==
            "recording: writes resumed after: No space left on device; 3 blocks (48 ticks) lost");
    REQUIRE(c.events[3].kind == EventKind::RecordStop);
    REQUIRE(event_text(c.events[3]) ==
            "record stop: 112 ticks, 0 tick drops, 0 event drops, 48 ticks and 0 events lost to write errors");
}

TEST_CASE("the note of a write failure survives the timed flushes and syncs of the outage",
          "[recorder][disk]") {
    TempFile f("note");
    std::atomic<bool> full{false};
    ManualClock clock;
    Recorder::Options o;
    o.block_ticks = 16;
    o.idle_sleep = 1ms;
    o.clock = clock.fn();
    o.io.write = [&](int fd, const void* p, std::size_t n) -> ssize_t {
        if (!full.load()) return ::write(fd, p, n);
        errno = ENOSPC;
        return -1;
    };
    Recorder rec(o);
    REQUIRE(rec.start(f.path, "{}"));
    full = true;
    for (std::uint64_t i = 0; i < 20; ++i) REQUIRE(rec.push(tick(i)));  // a refused block, 4 pending
    wait_until([&] { return rec.write_errors() == 1; });
    clock.ms = 10'000;  // flush_interval and sync_interval long past
    wait_until([&] { return rec.health().syncs == 1; });  // the timed sync ran: data before the outage is safe
    REQUIRE(rec.write_errors() == 1);  // and wrote nothing that the disk would refuse
    full = false;
    for (std::uint64_t i = 20; i < 32; ++i) REQUIRE(rec.push(tick(i)));  // completes the pending block
    wait_until([&] { return rec.records_written() == 16; });
    REQUIRE(rec.stop().lost_ticks == 16);
    const Contents c = read_back(f.path);
    REQUIRE(c.ticks.size() == 16);
    REQUIRE(c.ticks.front() == 16);
    REQUIRE(c.events.size() == 4);
    REQUIRE(event_text(c.events[1]) == "recording: write failed: No space left on device; 1 block (16 ticks) lost");
    REQUIRE(event_text(c.events[2]).find("recording: writes resumed after: No space left on device") == 0);
}

TEST_CASE("Recorder health starts clean and a new recording resets it", "[recorder][disk]") {
    TempFile a("bad"), b("good");
    std::atomic<bool> full{true};
    Recorder::Options o;
    o.block_ticks = 4;
    o.io.write = [&](int fd, const void* p, std::size_t n) -> ssize_t {
        // The header always lands; blocks fail while `full`.
        if (!full.load() || n < 4 || std::memcmp(p, "SBLK", 4) != 0) return ::write(fd, p, n);
        errno = EIO;
        return -1;
    };
    Recorder rec(o);
    REQUIRE(rec.health().write_errors == 0);
    REQUIRE(rec.start(a.path, "{}"));
    for (std::uint64_t i = 0; i < 8; ++i) REQUIRE(rec.push(tick(i)));
    const RecordingSummary sa = rec.stop();
    REQUIRE_FALSE(sa.ok);
    REQUIRE(sa.lost_ticks == 8);
    REQUIRE(rec.health().failing);  // still failing when it stopped
    REQUIRE(rec.health().last_error.find("Input/output error") != std::string::npos);

    full = false;
    REQUIRE(rec.start(b.path, "{}"));
    REQUIRE(rec.health().write_errors == 0);
    REQUIRE(rec.lost_ticks() == 0);
    REQUIRE(rec.push(tick(9)));
    const RecordingSummary sb = rec.stop();
    REQUIRE(sb.ok);
    REQUIRE(sb.write_errors == 0);
    REQUIRE(read_back(b.path).ticks == std::vector<std::uint64_t>{9});
}

TEST_CASE("Recorder fdatasyncs at sync_interval on its clock, and only at stop when it is 0",
          "[recorder][sync]") {
    TempFile f("sync");
    ManualClock clock;
    std::atomic<int> syncs{0};
    Recorder::Options o;
    o.block_ticks = 4;
    o.idle_sleep = 1ms;
    o.flush_interval = 100'000ms;  // keep the timed partial flush out of the way
    o.clock = clock.fn();
    o.io.fdatasync = [&](int fd) {
        syncs.fetch_add(1);
        return ::fdatasync(fd);
    };

    SECTION("every second of its clock while data arrives") {
        o.sync_interval = 1000ms;
        Recorder rec(o);
        REQUIRE(rec.start(f.path, "{}"));
        for (std::uint64_t i = 0; i < 8; ++i) REQUIRE(rec.push(tick(i)));
        wait_until([&] { return rec.records_written() == 8; });
        clock.ms = 999;  // not yet
        for (std::uint64_t i = 8; i < 16; ++i) REQUIRE(rec.push(tick(i)));
        wait_until([&] { return rec.records_written() == 16; });
        clock.ms = 1000;
        wait_until([&] { return rec.health().syncs == 1; });
        for (std::uint64_t i = 16; i < 18; ++i) REQUIRE(rec.push(tick(i)));  // half a block: pending
        clock.ms = 2000;
        wait_until([&] { return rec.health().syncs == 2; });
        // The sync wrote the pending partial block first (the timed flush is far off).
        wait_until([&] { return rec.records_written() == 18; });
        const RecordingSummary s = rec.stop();
        REQUIRE(s.ok);
        REQUIRE(syncs.load() == 3);  // at 1000, at 2000, at stop; none at 999
        REQUIRE(rec.health().syncs == 3);
        REQUIRE(rec.health().last_sync_ok);
    }
    SECTION("0: only at stop, however far the clock runs") {
        o.sync_interval = 0ms;
        Recorder rec(o);
        REQUIRE(rec.start(f.path, "{}"));
        for (std::uint64_t i = 0; i < 40; ++i) {
            REQUIRE(rec.push(tick(i)));
            if (i % 4 == 3) {
                wait_until([&] { return rec.records_written() == i + 1; });
                clock.ms += 3'600'000;
            }
        }
        REQUIRE(syncs.load() == 0);
        REQUIRE(rec.stop().ok);
        REQUIRE(syncs.load() == 1);
    }
}

TEST_CASE("Recorder reports a failing fdatasync in its health", "[recorder][sync]") {
    TempFile f("badsync");
    Recorder::Options o;
    o.sync_interval = 0ms;  // only the sync at stop, however slow this machine is
    o.io.fdatasync = [](int) {
        errno = EIO;
        return -1;
    };
    Recorder rec(o);
    REQUIRE(rec.start(f.path, "{}"));
    REQUIRE(rec.push(tick(1)));
    const RecordingSummary s = rec.stop();
    REQUIRE_FALSE(s.ok);
    REQUIRE(s.error == f.path + ": fdatasync: Input/output error");
    const RecorderHealth h = rec.health();
    REQUIRE_FALSE(h.last_sync_ok);
    REQUIRE(h.sync_errors == 1);
    REQUIRE(h.write_errors == 0);
    REQUIRE(read_back(f.path).ticks == std::vector<std::uint64_t>{1});  // the data itself landed
}
