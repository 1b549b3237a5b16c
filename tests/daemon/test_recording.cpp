// The recording format: CRC-32, round trip, torn tails, corruption, CSV export.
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

#include "suspd/recording/recording.hpp"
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
                events.push_back(make_event(i, static_cast<EventKind>(i / 100 % 6), "event at " + std::to_string(i)));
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

    RecordingReader r;
    REQUIRE(r.open(f.path));
    REQUIRE(r.format_version() == kFormatVersion);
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
        REQUIRE(w.append(a));
        REQUIRE(w.append(make_event(7, EventKind::Note, "say \"hi\"")));
        REQUIRE(w.close());
    }
    RecordingReader r;
    REQUIRE(r.open(f.path));
    std::ostringstream out, ev;
    REQUIRE(export_csv(r, out, &ev) == 1);
    REQUIRE(r.status().tail == TailState::Clean);
    REQUIRE(csv_columns().size() == 31);
    const std::string header =
        "t[s],tick,t_ns[ns],counter0[count],counter1[count],ai0[code],ai1[code],ai2[code],ai3[code],x_chassis[m],"
        "x_wheel[m],x_road[m],acc[m/s^2],x1[m],x2[m/s],x3[m],x4[m/s],d1hat[m/s],d2hat[m/s^2],S[m/s],u_cmd[V],u_out[V],"
        "latency_us[us],compute_us[us],state[enum],controller[enum],fault[enum],daq_status[enum],overruns[count],"
        "saturated[flag],missed[count]\n";
    // t[s] counts from the first tick; state Armed = 1, fault Overruns = 7 (their enum values).
    const std::string row = "0,7,7000000,0,0,0,0,512,0,0.1,0,0,0,0,0,0,0,0,0,0,0,-2.5,12.25,0,1,0,7,0,3,0,0\n";
    REQUIRE(out.str() == header + row);
    REQUIRE(ev.str() == "tick,t[s],kind,text\n7,0,note,\"say \"\"hi\"\"\"\n");
}
