// The recording format: CRC-32, round trip, torn tails, corruption, CSV export, and the
// version-2 files the reader still reads.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "suspd/recording/record_fields.hpp"
#include "suspd/recording/recording.hpp"
#include "suspd/recording/recording_info.hpp"
#include "temp_file.hpp"

using namespace suspd::daemon;
using suspd::test::TempFile;

namespace {

// A tick with every field set from i, so a misplaced byte anywhere shows up.
TickRecord make_tick(std::uint64_t i) {
    TickRecord r;
    r.tick = i;
    r.t_ns = static_cast<std::int64_t>(1'000'000 * i) - 7;
    r.counter[0] = static_cast<std::uint32_t>(3 * i);
    r.counter[1] = static_cast<std::uint32_t>(0xFFFF0000u + i);
    for (int k = 0; k < 4; ++k) r.ai[k] = static_cast<std::uint32_t>(i * 4 + k);
    const double x = static_cast<double>(i);
    r.x_chassis = 1e-3 * x;
    r.x_wheel = -2e-3 * x;
    r.x_road = 0.5 * x;
    r.acc = 9.81 + x;
    r.x1 = x / 3;
    r.x2 = x / 7;
    r.x3 = -x;
    r.x4 = x * x;
    r.d1hat = 1.0 / (1.0 + x);
    r.d2hat = -1.0 / (2.0 + x);
    r.S = x - 0.25;
    r.u_cmd = 0.001 * x;
    r.u_out = -0.001 * x;
    r.latency_us = static_cast<float>(i % 100);
    r.compute_us = 0.5f;
    r.state = static_cast<LoopState>(i % 3);
    r.controller = static_cast<std::uint8_t>(i % 4);
    r.fault = static_cast<FaultCause>(i % 10);
    r.daq_status = static_cast<std::uint8_t>(i % 2);
    r.overruns = static_cast<std::uint32_t>(i / 10);
    r.saturated = static_cast<std::uint8_t>(i % 2);
    r.missed = static_cast<std::uint32_t>(i % 5);
    r.road_cmd = 0.01 + 1e-4 * x;  // never 0, so a reader that drops it shows
    return r;
}

std::vector<unsigned char> slurp(const std::string& path) { return suspd::test::read_bytes(path); }

void dump(const std::string& path, const std::vector<unsigned char>& bytes, std::size_t n) {
    suspd::test::write_bytes(path, bytes, n);
}

// Writes ticks 0..n-1, block_ticks per block.
void write_ticks(const std::string& path, std::size_t n, std::size_t block_ticks, const std::string& json) {
    RecordingWriter w(block_ticks, 4);
    REQUIRE(w.open(path, json));
    for (std::size_t i = 0; i < n; ++i) REQUIRE(w.append(make_tick(i)));
    REQUIRE(w.close());
}

constexpr std::size_t kTickBlockBytes(std::size_t n) { return 16 + n * sizeof(TickRecord) + 4; }
constexpr std::size_t header_bytes(std::size_t json_len) { return 8 + 16 + json_len + 4; }

void put_u32(std::vector<unsigned char>& b, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<unsigned char>(v >> (8 * i)));
}
// The CRC of b's bytes from `from` to its end, appended.
void put_crc(std::vector<unsigned char>& b, std::size_t from) { put_u32(b, crc32(b.data() + from, b.size() - from)); }

// A file header by hand, as recording.hpp lays it out: magic, version, record sizes, JSON, CRC.
std::vector<unsigned char> file_header(std::uint32_t version, std::uint32_t tick_size, std::uint32_t event_size,
                                       const std::string& json) {
    std::vector<unsigned char> b(kFileMagic, kFileMagic + 8);
    put_u32(b, version);
    put_u32(b, tick_size);
    put_u32(b, event_size);
    put_u32(b, static_cast<std::uint32_t>(json.size()));
    b.insert(b.end(), json.begin(), json.end());
    put_crc(b, 8);
    return b;
}

// A block by hand: magic, kind, reserved, count, payload bytes, payload, CRC of kind..payload.
void append_block(std::vector<unsigned char>& b, BlockKind kind, std::uint32_t count,
                  const std::vector<unsigned char>& payload) {
    b.insert(b.end(), {0x53, 0x42, 0x4C, 0x4B});  // "SBLK"
    const std::size_t start = b.size();
    b.push_back(static_cast<unsigned char>(kind));
    b.insert(b.end(), {0, 0, 0});
    put_u32(b, count);
    put_u32(b, static_cast<std::uint32_t>(payload.size()));
    b.insert(b.end(), payload.begin(), payload.end());
    put_crc(b, start);
}

// The ticks as version 2 wrote them: each record's first 168 bytes.
std::vector<unsigned char> v2_payload(const std::vector<TickRecord>& ticks) {
    std::vector<unsigned char> p;
    for (const TickRecord& t : ticks) {
        const auto* bytes = reinterpret_cast<const unsigned char*>(&t);
        p.insert(p.end(), bytes, bytes + 168);
    }
    return p;
}

// A version-2 file: header (168/136), one block of `ticks`, one of `events`.
std::vector<unsigned char> v2_file(const std::string& json, const std::vector<TickRecord>& ticks,
                                   const std::vector<EventRecord>& events) {
    std::vector<unsigned char> b = file_header(2, 168, 136, json);
    append_block(b, BlockKind::Ticks, static_cast<std::uint32_t>(ticks.size()), v2_payload(ticks));
    const auto* e = reinterpret_cast<const unsigned char*>(events.data());
    append_block(b, BlockKind::Events, static_cast<std::uint32_t>(events.size()),
                 std::vector<unsigned char>(e, e + events.size() * sizeof(EventRecord)));
    return b;
}

}  // namespace

TEST_CASE("crc32 matches the standard check value and composes", "[recording][crc]") {
    // The CRC-32/ISO-HDLC check value: crc32("123456789") = 0xCBF43926 (Rocksoft catalogue).
    const char* s = "123456789";
    REQUIRE(crc32(s, 9) == 0xCBF43926u);
    REQUIRE(crc32(s, 0) == 0u);  // no bytes: ~(~0) = 0
    // Incremental: the CRC of the whole equals the CRC of the tail seeded with the head's.
    REQUIRE(crc32(s + 4, 5, crc32(s, 4)) == 0xCBF43926u);
}

TEST_CASE("make_event keeps the text NUL-terminated and cut to fit", "[recording]") {
    const EventRecord e = make_event(42, EventKind::GainChange, "lambda=12");
    REQUIRE(e.tick == 42);
    REQUIRE(e.kind == EventKind::GainChange);
    REQUIRE(event_text(e) == "lambda=12");
    const std::string long_text(300, 'x');
    const EventRecord l = make_event(1, EventKind::Note, long_text);
    REQUIRE(event_text(l).size() == EventRecord::kTextSize - 1);  // 119 characters and the NUL
    REQUIRE(l.text[EventRecord::kTextSize - 1] == '\0');
}

TEST_CASE("a recording reads back byte-identical ticks, events and header", "[recording]") {
    TempFile f("roundtrip");
    const std::string json = R"({"version":1,"backend":"sim","rate_hz":1000,"gains":{"lambda":12.5}})";
    constexpr std::size_t kTicks = 1000, kEvents = 10;
    std::vector<TickRecord> ticks;
    std::vector<EventRecord> events;
    {
        RecordingWriter w(64, 4);
        REQUIRE(w.open(f.path, json));
        for (std::size_t i = 0; i < kTicks; ++i) {
            ticks.push_back(make_tick(i));
            REQUIRE(w.append(ticks.back()));
            if (i % 100 == 0) {
                events.push_back(make_event(i, static_cast<EventKind>(i / 100 % 7), "event at " + std::to_string(i)));
                REQUIRE(w.append(events.back()));
            }
        }
        REQUIRE(w.close());
        // 1000 ticks = 15 blocks of 64 + one of 40; 10 events = 2 blocks of 4 + one of 2.
        REQUIRE(w.blocks_written() == 16 + 3);
        REQUIRE(w.ticks_written() == kTicks);
        REQUIRE(w.events_written() == kEvents);
    }
    // Size from the layout: header, then each block's 16-byte header, payload and 4-byte CRC.
    const std::size_t expected_size = header_bytes(json.size()) + 15 * kTickBlockBytes(64) + kTickBlockBytes(40) +
                                      3 * (16 + 4) + kEvents * sizeof(EventRecord);
    REQUIRE(slurp(f.path).size() == expected_size);

    // Version 3 in the header, with the 176-byte tick record.
    const auto bytes = slurp(f.path);
    REQUIRE(std::vector<unsigned char>(bytes.begin() + 8, bytes.begin() + 20) ==
            std::vector<unsigned char>{3, 0, 0, 0, 176, 0, 0, 0, 136, 0, 0, 0});

    RecordingReader r;
    REQUIRE(r.open(f.path));
    REQUIRE(kFormatVersion == 3);
    REQUIRE(r.format_version() == 3);
    REQUIRE(r.file_tick_bytes() == 176);
    REQUIRE(r.header_json() == json);
    std::vector<TickRecord> got_ticks;
    std::vector<EventRecord> got_events;
    const ReadStatus& st = r.for_each([&](const TickRecord& t) { got_ticks.push_back(t); },
                                      [&](const EventRecord& e) { got_events.push_back(e); });
    REQUIRE(st.finished);
    REQUIRE(st.tail == TailState::Clean);
    REQUIRE(st.blocks == 19);
    REQUIRE(st.ticks == kTicks);
    REQUIRE(st.events == kEvents);
    REQUIRE(st.tail_offset == expected_size);
    REQUIRE(got_ticks.size() == kTicks);
    REQUIRE(got_events.size() == kEvents);
    REQUIRE(std::memcmp(got_ticks.data(), ticks.data(), kTicks * sizeof(TickRecord)) == 0);
    REQUIRE(std::memcmp(got_events.data(), events.data(), kEvents * sizeof(EventRecord)) == 0);
    REQUIRE(got_ticks[999].road_cmd == ticks[999].road_cmd);  // 0.01 + 0.0999, the field appended in 3
    REQUIRE(got_events[6].kind == EventKind::Experiment);
}

TEST_CASE("a file cut anywhere in its last block yields every complete block and a torn tail", "[recording]") {
    TempFile f("full"), cut("cut");
    const std::string json = "{}";
    write_ticks(f.path, 24, 8, json);  // three blocks of 8 ticks
    const auto bytes = slurp(f.path);
    const std::size_t last_start = header_bytes(json.size()) + 2 * kTickBlockBytes(8);
    REQUIRE(bytes.size() == last_start + kTickBlockBytes(8));

    for (std::size_t n = last_start; n < bytes.size(); ++n) {  // every byte offset of the last block
        dump(cut.path, bytes, n);
        RecordingReader r;
        REQUIRE(r.open(cut.path));
        std::uint64_t last_tick = 0;
        const ReadStatus& st = r.for_each([&](const TickRecord& t) { last_tick = t.tick; }, {});
        INFO("cut at " << n);
        REQUIRE(st.blocks == 2);
        REQUIRE(st.ticks == 16);
        REQUIRE(last_tick == 15);
        REQUIRE(st.tail_offset == last_start);
        // Cut exactly on the boundary the file is a shorter but complete recording.
        REQUIRE(st.tail == (n == last_start ? TailState::Clean : TailState::Torn));
    }
}

TEST_CASE("a writer killed with SIGKILL leaves every complete block readable", "[recording][kill]") {
    TempFile f("killed");
    constexpr std::size_t kBlock = 64;
    constexpr std::uint64_t kMax = 200'000;  // = 3125 blocks of 64: bounds the file if the kill comes late
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
        RecordingWriter w(kBlock, 4);
        if (!w.open(f.path, "{}")) ::_exit(2);
        for (std::uint64_t i = 0; i < kMax; ++i) w.append(make_tick(i));
        while (true) ::pause();  // never closes: only SIGKILL ends it
    }
    // Kill it once at least three blocks are on disk, wherever it is in its writes.
    const std::size_t want = header_bytes(2) + 3 * kTickBlockBytes(kBlock);
    for (int i = 0; i < 10000; ++i) {
        std::error_code ec;
        if (std::filesystem::file_size(f.path, ec) >= want && !ec) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    REQUIRE(::kill(child, SIGKILL) == 0);
    int status = 0;
    REQUIRE(::waitpid(child, &status, 0) == child);
    REQUIRE(WIFSIGNALED(status));

    RecordingReader r;
    REQUIRE(r.open(f.path));
    std::uint64_t expect = 0;
    bool contiguous = true;
    const ReadStatus& st = r.for_each(
        [&](const TickRecord& t) {
            const TickRecord want_tick = make_tick(expect);
            if (std::memcmp(&t, &want_tick, sizeof t) != 0) contiguous = false;
            ++expect;
        },
        {});
    // Whatever the instant of the kill: no corrupt block, the ticks are exactly 0..N-1 in
    // whole blocks (the writer only writes full blocks), and at least the three awaited.
    REQUIRE(st.tail != TailState::Corrupt);
    REQUIRE(contiguous);
    REQUIRE(st.ticks == expect);
    REQUIRE(st.ticks % kBlock == 0);
    REQUIRE(st.ticks >= 3 * kBlock);
}

TEST_CASE("a file cut inside its header does not open", "[recording]") {
    TempFile f("full"), cut("cut");
    write_ticks(f.path, 8, 8, R"({"a":1})");
    const auto bytes = slurp(f.path);
    for (std::size_t n = 0; n < header_bytes(7); ++n) {
        dump(cut.path, bytes, n);
        RecordingReader r;
        INFO("cut at " << n);
        REQUIRE_FALSE(r.open(cut.path));
    }
    dump(cut.path, bytes, header_bytes(7));  // header only: opens, no blocks, clean
    RecordingReader r;
    REQUIRE(r.open(cut.path));
    REQUIRE(r.for_each({}, {}).tail == TailState::Clean);
    REQUIRE(r.status().blocks == 0);
}

TEST_CASE("a damaged block costs only itself: the reader resyncs at the next block", "[recording][resync]") {
    TempFile f("full"), bad("bad");
    const std::string json = "{}";
    write_ticks(f.path, 24, 8, json);
    const auto bytes = slurp(f.path);
    const std::size_t b1 = header_bytes(json.size()) + kTickBlockBytes(8);  // second block's offset

    std::vector<std::uint64_t> got;
    auto read_damaged = [&](std::size_t at, unsigned char x) {
        auto copy = bytes;
        copy[at] ^= x;
        dump(bad.path, copy, copy.size());
        RecordingReader r;
        REQUIRE(r.open(bad.path));
        got.clear();
        return r.for_each([&](const TickRecord& t) { got.push_back(t.tick); }, {});
    };
    auto require_block1_lost = [&](const ReadStatus& st, const char* reason) {
        REQUIRE(st.blocks == 2);
        REQUIRE(st.ticks == 16);
        REQUIRE(st.tail == TailState::Clean);  // the file itself ends well
        REQUIRE(st.tail_offset == bytes.size());
        REQUIRE(st.gaps.size() == 1);
        REQUIRE(st.gaps[0].offset == b1);
        REQUIRE(st.gaps[0].bytes == kTickBlockBytes(8));
        REQUIRE(st.gap_bytes == kTickBlockBytes(8));
        REQUIRE(st.gaps[0].reason.find(reason) != std::string::npos);
        REQUIRE(got.size() == 16);
        REQUIRE(got[7] == 7);
        REQUIRE(got[8] == 16);  // ticks 8..15 (block 1) are gone, the rest are there
    };
    SECTION("a flipped payload bit") { require_block1_lost(read_damaged(b1 + 16 + 100, 0x01), "CRC"); }
    SECTION("a damaged stored CRC") { require_block1_lost(read_damaged(b1 + kTickBlockBytes(8) - 1, 0x80), "CRC"); }
    SECTION("a damaged count (the CRC covers the block header too)") {
        require_block1_lost(read_damaged(b1 + 8, 0x01), "length");  // count 8 -> 9, payload bytes unchanged
    }
    SECTION("a damaged block magic") { require_block1_lost(read_damaged(b1, 0xFF), "magic"); }
    SECTION("a damaged last block: the tail is corrupt there") {
        const std::size_t b2 = b1 + kTickBlockBytes(8);
        const ReadStatus st = read_damaged(b2 + 40, 0x10);
        REQUIRE(st.blocks == 2);
        REQUIRE(st.ticks == 16);
        REQUIRE(st.gaps.empty());
        REQUIRE(st.tail == TailState::Corrupt);
        REQUIRE(st.tail_offset == b2);
        REQUIRE(st.message.find("CRC") != std::string::npos);
        REQUIRE(st.message.find(std::to_string(b2)) != std::string::npos);
    }
    SECTION("a damaged header JSON") {
        auto copy = bytes;
        copy[8 + 16] ^= 0x01;
        dump(bad.path, copy, copy.size());
        RecordingReader r;
        REQUIRE_FALSE(r.open(bad.path));
        REQUIRE(r.error().find("CRC") != std::string::npos);
    }
}

TEST_CASE("a verified block of an unknown kind is skipped", "[recording]") {
    TempFile f("unknown");
    write_ticks(f.path, 8, 8, "{}");
    // Hand-built block of kind 7 with a 5-byte payload, CRC over bytes 4.. as the format says.
    std::vector<unsigned char> blk = {0x53, 0x42, 0x4C, 0x4B, 7, 0, 0, 0, 1, 0, 0, 0, 5, 0, 0, 0, 'h', 'e', 'l', 'l', 'o'};
    const std::uint32_t crc = crc32(blk.data() + 4, blk.size() - 4);
    for (int i = 0; i < 4; ++i) blk.push_back(static_cast<unsigned char>(crc >> (8 * i)));
    {
        std::ofstream out(f.path, std::ios::binary | std::ios::app);
        out.write(reinterpret_cast<const char*>(blk.data()), static_cast<std::streamsize>(blk.size()));
    }
    RecordingReader r;
    REQUIRE(r.open(f.path));
    const ReadStatus& st = r.for_each({}, {});
    REQUIRE(st.tail == TailState::Clean);
    REQUIRE(st.ticks == 8);
    REQUIRE(st.blocks == 2);
    REQUIRE(st.skipped_blocks == 1);
}

TEST_CASE("the writer refuses to overwrite, the reader refuses other files", "[recording]") {
    TempFile f("exists");
    write_ticks(f.path, 1, 8, "{}");
    RecordingWriter w;
    REQUIRE_FALSE(w.open(f.path, "{}"));
    REQUIRE(w.error().find("refusing to overwrite") != std::string::npos);
    REQUIRE(w.open(f.path, "{}", RecordingWriter::OpenMode::Truncate));
    REQUIRE(w.close());

    TempFile other("other");
    {
        std::ofstream o(other.path);
        o << "tick,t_ns\n1,2\n";
    }
    RecordingReader r;
    REQUIRE_FALSE(r.open(other.path));
    REQUIRE(r.error().find("bad magic") != std::string::npos);
}

TEST_CASE("export_csv writes named columns and one exact row per tick", "[recording][csv]") {
    TempFile f("csv");
    {
        RecordingWriter w(8, 4);
        REQUIRE(w.open(f.path, "{}"));
        TickRecord a;
        a.tick = 7;
        a.t_ns = 7000000;
        a.ai[2] = 512;
        a.x_chassis = 0.1;  // shortest round-trip form of the double nearest 0.1 is "0.1"
        a.u_out = -2.5;
        a.latency_us = 12.25f;
        a.state = LoopState::Armed;
        a.fault = FaultCause::Overruns;
        a.overruns = 3;
        a.road_cmd = -0.015;
        REQUIRE(w.append(a));
        REQUIRE(w.append(make_event(7, EventKind::Note, "say \"hi\"")));
        REQUIRE(w.close());
    }
    RecordingReader r;
    REQUIRE(r.open(f.path));
    std::ostringstream out, ev;
    REQUIRE(export_csv(r, out, &ev) == 1);
    REQUIRE(r.status().tail == TailState::Clean);
    REQUIRE(csv_columns().size() == 32);
    const std::string header =
        "t[s],tick,t_ns[ns],counter0[count],counter1[count],ai0[code],ai1[code],ai2[code],ai3[code],x_chassis[m],"
        "x_wheel[m],x_road[m],acc[m/s^2],x1[m],x2[m/s],x3[m],x4[m/s],d1hat[m/s],d2hat[m/s^2],S[m/s],u_cmd[V],u_out[V],"
        "latency_us[us],compute_us[us],state[enum],controller[enum],fault[enum],daq_status[enum],overruns[count],"
        "saturated[flag],missed[count],road_cmd[m]\n";
    // t[s] counts from the first tick; state Armed = 1, fault Overruns = 7 (their enum values).
    const std::string row = "0,7,7000000,0,0,0,0,512,0,0.1,0,0,0,0,0,0,0,0,0,0,0,-2.5,12.25,0,1,0,7,0,3,0,0,-0.015\n";
    REQUIRE(out.str() == header + row);
    REQUIRE(ev.str() == "tick,t[s],kind,text\n7,0,note,\"say \"\"hi\"\"\"\n");
}

TEST_CASE("a version-2 file reads with each tick widened: road_cmd 0, every other field intact", "[recording][v2]") {
    TempFile f("v2");
    const std::string json = R"({"backend":"sim","rate_hz":1000})";
    std::vector<TickRecord> ticks;
    for (std::uint64_t i = 0; i < 5; ++i) ticks.push_back(make_tick(100 + i));
    const std::vector<EventRecord> events = {make_event(100, EventKind::RecordStart, "record start"),
                                             make_event(104, EventKind::GainChange, "lambda=12")};
    const auto bytes = v2_file(json, ticks, events);
    // Header, a block of 5 v2 ticks, a block of 2 events: nothing of version 3's size in it.
    REQUIRE(bytes.size() == header_bytes(json.size()) + (16 + 5 * 168 + 4) + (16 + 2 * 136 + 4));
    dump(f.path, bytes, bytes.size());

    RecordingReader r;
    REQUIRE(r.open(f.path));
    REQUIRE(r.format_version() == 2);
    REQUIRE(r.file_tick_bytes() == kTickRecordBytesV2);
    REQUIRE(r.header_json() == json);
    std::vector<TickRecord> got;
    std::vector<EventRecord> got_events;
    const ReadStatus& st = r.for_each([&](const TickRecord& t) { got.push_back(t); },
                                      [&](const EventRecord& e) { got_events.push_back(e); });
    REQUIRE(st.tail == TailState::Clean);
    REQUIRE(st.gaps.empty());
    REQUIRE(st.blocks == 2);
    REQUIRE(st.ticks == 5);
    REQUIRE(st.tail_offset == bytes.size());
    REQUIRE(got.size() == 5);
    for (std::size_t i = 0; i < got.size(); ++i) {
        INFO("tick " << i);
        REQUIRE(ticks[i].road_cmd != 0.0);  // the file could not hold it: the reader must not invent it
        REQUIRE(got[i].road_cmd == 0.0);
        // Every byte before road_cmd is the file's (padding included), so every other field is.
        REQUIRE(std::memcmp(&got[i], &ticks[i], kTickRecordBytesV2) == 0);
        REQUIRE(got[i].tick == 100 + i);
        REQUIRE(got[i].x_road == ticks[i].x_road);
        REQUIRE(got[i].saturated == ticks[i].saturated);
        REQUIRE(got[i].missed == ticks[i].missed);
    }
    REQUIRE(got_events.size() == 2);
    REQUIRE(std::memcmp(got_events.data(), events.data(), 2 * sizeof(EventRecord)) == 0);

    SECTION("the CSV export has the road_cmd column, zero") {
        RecordingReader again;
        REQUIRE(again.open(f.path));
        std::ostringstream out;
        REQUIRE(export_csv(again, out) == 5);
        std::istringstream in(out.str());
        std::string head, row;
        REQUIRE(std::getline(in, head));
        REQUIRE(head.substr(head.rfind(',') + 1) == "road_cmd[m]");
        while (std::getline(in, row)) REQUIRE(row.substr(row.rfind(',') + 1) == "0");
    }
    SECTION("recording info says version 2, and that road_cmd reads as 0") {
        const RecordingInfo in = summarize_recording(f.path);
        REQUIRE(in.recording);
        REQUIRE(in.intact());
        REQUIRE(in.format_version == 2);
        REQUIRE(in.ticks == 5);
        REQUIRE(info_json(in)["format_version"] == 2);
        REQUIRE(info_text(in).find("format 2 (older: no road_cmd, read as 0)") != std::string::npos);
    }
    SECTION("a damaged version-2 block is skipped at the version-2 block length") {
        // Two tick blocks; the first's payload damaged: the reader resyncs to the second.
        auto two = file_header(2, 168, 136, json);
        append_block(two, BlockKind::Ticks, 2, v2_payload({ticks[0], ticks[1]}));
        const std::size_t second = two.size();
        append_block(two, BlockKind::Ticks, 3, v2_payload({ticks[2], ticks[3], ticks[4]}));
        two[header_bytes(json.size()) + 16 + 50] ^= 0x04;
        dump(f.path, two, two.size());
        RecordingReader d;
        REQUIRE(d.open(f.path));
        std::vector<std::uint64_t> seen;
        const ReadStatus& ds = d.for_each([&](const TickRecord& t) { seen.push_back(t.tick); }, {});
        REQUIRE(ds.tail == TailState::Clean);
        REQUIRE(ds.gaps.size() == 1);
        REQUIRE(ds.gaps[0].offset == header_bytes(json.size()));
        REQUIRE(ds.gaps[0].bytes == second - header_bytes(json.size()));
        REQUIRE(seen == std::vector<std::uint64_t>{102, 103, 104});
    }
    SECTION("a version-2 block holding version-3 records is an impossible length") {
        auto mixed = file_header(2, 168, 136, json);
        const auto* t = reinterpret_cast<const unsigned char*>(ticks.data());
        append_block(mixed, BlockKind::Ticks, 1, std::vector<unsigned char>(t, t + sizeof(TickRecord)));
        dump(f.path, mixed, mixed.size());
        RecordingReader d;
        REQUIRE(d.open(f.path));
        const ReadStatus& ds = d.for_each({}, {});
        REQUIRE(ds.ticks == 0);
        REQUIRE(ds.tail == TailState::Corrupt);
        REQUIRE(ds.message.find("impossible block length") != std::string::npos);
    }
}

TEST_CASE("a header of another version, or with the other version's sizes, is refused and says why", "[recording][v2]") {
    TempFile f("version");
    auto refused = [&](std::uint32_t version, std::uint32_t tick_size) {
        auto b = file_header(version, tick_size, 136, "{}");
        append_block(b, BlockKind::Ticks, 0, {});
        dump(f.path, b, b.size());
        RecordingReader r;
        REQUIRE_FALSE(r.open(f.path));
        return r.error();
    };
    SECTION("version 4: names the file's version and this build's") {
        const std::string e = refused(4, 176);
        REQUIRE(e.find("format version 4") != std::string::npos);
        REQUIRE(e.find("reads versions 2 to 3") != std::string::npos);
    }
    SECTION("version 1 is too old") { REQUIRE(refused(1, 168).find("format version 1") != std::string::npos); }
    SECTION("version 2 with version 3's tick size") {
        const std::string e = refused(2, 176);
        REQUIRE(e.find("record sizes 176/136 differ from format version 2's 168/136") != std::string::npos);
    }
    SECTION("version 3 with version 2's tick size") {
        const std::string e = refused(3, 168);
        REQUIRE(e.find("record sizes 168/136 differ from format version 3's 176/136") != std::string::npos);
    }
    SECTION("the same headers with their own sizes open") {
        for (const auto& [v, size] : {std::pair{2u, 168u}, std::pair{3u, 176u}}) {
            auto b = file_header(v, size, 136, "{}");
            dump(f.path, b, b.size());
            RecordingReader r;
            INFO("version " << v);
            REQUIRE(r.open(f.path));
            REQUIRE(r.format_version() == v);
            REQUIRE(r.file_tick_bytes() == size);
        }
    }
}
