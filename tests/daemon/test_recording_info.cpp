// `suspd recording info`'s summary: header, ticks, events from both sources, tail, gaps,
// and files that are no recording or are hostile.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "suspd/recording/recording.hpp"
#include "suspd/recording/recording_info.hpp"
#include "temp_file.hpp"

using namespace suspd::daemon;
using suspd::test::TempFile;

namespace {

TickRecord tick(std::uint64_t i, LoopState s, FaultCause c = FaultCause::None) {
    TickRecord r;
    r.tick = i;
    r.t_ns = static_cast<std::int64_t>(i) * 1'000'000;
    r.state = s;
    r.fault = c;
    r.controller = 2;
    return r;
}

// 0..299: IDLE to 99, ARMED to 199, then FAULT (acceleration); tick 150 missing; events
// around them as the daemon writes them.
void write_run(const std::string& path, std::size_t block_ticks = 50) {
    RecordingWriter w(block_ticks, 4);
    REQUIRE(w.open(path, R"({"suspd_version":"0.1.0","backend":"sim","rate_hz":1000,)"
                         R"("start_time":"2026-12-15T05:00:00.000Z","controller":"smc-ndob",)"
                         R"("build":{"git":"abc123","compiler":"GNU 12","build_type":"Release"}})"));
    REQUIRE(w.append(make_event(0, EventKind::RecordStart, "record start: run.rec")));
    for (std::uint64_t i = 0; i < 300; ++i) {
        if (i == 150) continue;
        if (i == 100) REQUIRE(w.append(make_event(100, EventKind::StateChange, "arm by uid 1000 pid 42")));
        if (i == 120) REQUIRE(w.append(make_event(120, EventKind::GainChange, "lambda 10 -> 12 <- uid 1000")));
        const LoopState s = i < 100 ? LoopState::Idle : i < 200 ? LoopState::Armed : LoopState::Fault;
        REQUIRE(w.append(tick(i, s, s == LoopState::Fault ? FaultCause::Acceleration : FaultCause::None)));
    }
    REQUIRE(w.append(make_event(299, EventKind::RecordStop, "record stop: 299 ticks")));
    REQUIRE(w.close());
}

std::vector<char> bytes_of(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void put(const std::string& path, const std::vector<char>& b) {
    std::ofstream(path, std::ios::binary | std::ios::trunc).write(b.data(), static_cast<std::streamsize>(b.size()));
}

std::vector<std::string> kinds_at(const RecordingInfo& in, std::uint64_t tick) {
    std::vector<std::string> k;
    for (const auto& e : in.events)
        if (e.tick == tick) k.push_back(e.kind + ": " + e.text);
    return k;
}

}  // namespace

TEST_CASE("recording info: header, ticks, duration, events from records and ticks, a tick gap", "[recording][info]") {
    TempFile f("info");
    write_run(f.path);
    const RecordingInfo in = summarize_recording(f.path);
    REQUIRE(in.recording);
    REQUIRE(in.header_json_ok);
    REQUIRE(in.suspd_version == "0.1.0");
    REQUIRE(in.build == "abc123, GNU 12, Release");
    REQUIRE(in.backend == "sim");
    REQUIRE(in.rate_hz == 1000.0);
    REQUIRE(in.start_time == "2026-12-15T05:00:00.000Z");
    REQUIRE(in.controller == "smc-ndob");
    REQUIRE(in.ticks == 299);
    REQUIRE(in.first_tick == 0);
    REQUIRE(in.last_tick == 299);
    REQUIRE(in.duration_s() == Approx(0.299));
    REQUIRE(in.missing_ticks == 1);
    REQUIRE(in.tick_gaps.size() == 1);
    REQUIRE(in.tick_gaps[0].after_tick == 149);
    REQUIRE(in.event_records == 4);
    REQUIRE(kinds_at(in, 0) == std::vector<std::string>{"record_start: record start: run.rec"});
    REQUIRE(kinds_at(in, 100) ==
            std::vector<std::string>{"state_change: arm by uid 1000 pid 42", "state: IDLE -> ARMED"});
    REQUIRE(kinds_at(in, 120) == std::vector<std::string>{"gain_change: lambda 10 -> 12 <- uid 1000"});
    REQUIRE(kinds_at(in, 200) == std::vector<std::string>{"fault: acceleration"});
    REQUIRE(in.events.back().kind == "record_stop");
    REQUIRE(in.status.tail == TailState::Clean);
    REQUIRE_FALSE(in.intact());  // a tick is missing
    const nlohmann::json j = info_json(in);
    REQUIRE(j["ticks"] == 299);
    REQUIRE(j["tail"]["state"] == "clean");
    REQUIRE(j["missing_ticks"] == 1);
    REQUIRE(j["events"][4]["kind"] == "fault");
    REQUIRE(j["events"][4]["source"] == "ticks");
    REQUIRE(j["events"][3]["source"] == "event");
    REQUIRE(j["header"]["backend"] == "sim");
    const std::string text = info_text(in);
    REQUIRE_THAT(text, Catch::Contains("fault         acceleration"));
    REQUIRE_THAT(text, Catch::Contains("after tick 149: 1"));
}

TEST_CASE("recording info on a torn and on a corrupt file reports what it reads", "[recording][info]") {
    TempFile f("info-damaged");
    write_run(f.path);
    const std::vector<char> good = bytes_of(f.path);
    SECTION("torn: cut inside the last block") {
        std::vector<char> b(good.begin(), good.end() - 10);
        put(f.path, b);
        const RecordingInfo in = summarize_recording(f.path);
        REQUIRE(in.recording);
        REQUIRE(in.status.tail == TailState::Torn);
        REQUIRE(in.ticks > 0);
        REQUIRE_FALSE(in.intact());
        REQUIRE_THAT(info_text(in), Catch::Contains("torn at offset " + std::to_string(in.status.tail_offset)));
    }
    SECTION("a corrupt block in the middle: a gap, reading goes on") {
        std::vector<char> b = good;
        // The second block's payload (the header is 24 + JSON + 4 bytes): flip one byte.
        const RecordingInfo clean = summarize_recording(f.path);
        REQUIRE(clean.status.gaps.empty());
        std::size_t at = good.size() / 2;
        b[at] = static_cast<char>(b[at] ^ 0x01);
        put(f.path, b);
        const RecordingInfo in = summarize_recording(f.path);
        REQUIRE(in.status.gaps.size() == 1);
        REQUIRE(in.status.tail == TailState::Clean);
        REQUIRE(in.ticks + in.missing_ticks == clean.ticks + clean.missing_ticks);
        REQUIRE(in.ticks < clean.ticks);
        REQUIRE_THAT(info_text(in), Catch::Contains("CRC mismatch in the block"));
        REQUIRE(info_json(in)["gaps"][0]["offset"] == in.status.gaps[0].offset);
    }
}

TEST_CASE("recording info: files that are no recording say why, none throws", "[recording][info]") {
    TempFile f("info-not");
    SECTION("text") {
        std::ofstream(f.path) << "tick,t_ns\n1,2\n";
        const RecordingInfo in = summarize_recording(f.path);
        REQUIRE_FALSE(in.recording);
        REQUIRE_THAT(in.error, Catch::Contains("not a suspd recording (bad magic)"));
        REQUIRE(info_json(in)["recording"] == false);
    }
    SECTION("empty") {
        std::ofstream(f.path).flush();
        REQUIRE_THAT(summarize_recording(f.path).error, Catch::Contains("truncated header"));
    }
    SECTION("missing") { REQUIRE_THAT(summarize_recording(f.path).error, Catch::Contains("cannot open")); }
    SECTION("a directory") {
        REQUIRE(::mkdir(f.path.c_str(), 0700) == 0);
        REQUIRE_THAT(summarize_recording(f.path).error, Catch::Contains("a directory"));
        ::rmdir(f.path.c_str());
    }
    SECTION("a FIFO: refused at once, not waited on") {
        REQUIRE(::mkfifo(f.path.c_str(), 0600) == 0);
        REQUIRE_THAT(summarize_recording(f.path).error, Catch::Contains("not a regular file"));
    }
}

TEST_CASE("recording info: a hostile header and event texts do not throw", "[recording][info]") {
    TempFile f("info-hostile");
    RecordingWriter w;
    REQUIRE(w.open(f.path, R"({"rate_hz":"fast","backend":5,"build":[1],"start_time":null})"));
    REQUIRE(w.append(make_event(3, EventKind::Note, "\xff\xfe bad utf-8 \x01")));
    REQUIRE(w.append(make_event(1, static_cast<EventKind>(200), "unknown kind")));
    REQUIRE(w.close());
    const RecordingInfo in = summarize_recording(f.path);
    REQUIRE(in.header_json_ok);
    REQUIRE(in.rate_hz == 0.0);
    REQUIRE(in.backend.empty());
    REQUIRE(in.events.size() == 2);
    REQUIRE(in.events[0].tick == 1);  // sorted by tick
    REQUIRE(in.events[0].kind == "unknown");
    REQUIRE_NOTHROW(info_json(in).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    REQUIRE_THAT(info_text(in), Catch::Contains("\\x01"));

    RecordingWriter w2;
    REQUIRE(w2.open(f.path, "not json {", RecordingWriter::OpenMode::Truncate));
    REQUIRE(w2.close());
    const RecordingInfo bad = summarize_recording(f.path);
    REQUIRE(bad.recording);
    REQUIRE_FALSE(bad.header_json_ok);
    REQUIRE(bad.header_error == "the header is not JSON");
    REQUIRE_FALSE(bad.intact());
}
