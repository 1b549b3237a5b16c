// Truncation and corruption, exhaustively on a small recording: cut at every byte offset,
// flip every byte; and resync past damaged regions longer than the reader's scan window.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "suspd/recording/recording.hpp"
#include "temp_file.hpp"

using namespace suspd::daemon;
using suspd::test::read_bytes;
using suspd::test::TempFile;
using suspd::test::write_bytes;

namespace {

// A block as the complete file has it: where it starts and ends, and its first record.
struct BlockAt {
    std::uint64_t offset = 0, end = 0;
    BlockKind kind = BlockKind::Ticks;
    std::uint64_t first = 0;  // tick number of the first record
};

struct Read {
    bool opened = false;
    std::string error;
    std::vector<BlockAt> blocks;
    ReadStatus status;
};

Read read_all(const std::string& path) {
    Read r;
    RecordingReader rd;
    r.opened = rd.open(path);
    r.error = rd.error();
    if (!r.opened) return r;
    RecordingBlock b;
    while (rd.next_block(b)) {
        BlockAt a;
        a.offset = b.offset;
        a.kind = b.kind;
        const std::size_t n = b.kind == BlockKind::Ticks ? b.ticks.size() : b.events.size();
        const std::size_t rec = b.kind == BlockKind::Ticks ? rd.file_tick_bytes() : sizeof(EventRecord);
        a.end = b.offset + 16 + n * rec + 4;
        a.first = b.kind == BlockKind::Ticks ? b.ticks.front().tick : b.events.front().tick;
        r.blocks.push_back(a);
    }
    r.status = rd.status();
    return r;
}

bool same_blocks(const std::vector<BlockAt>& a, const std::vector<BlockAt>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i].offset != b[i].offset || a[i].end != b[i].end || a[i].kind != b[i].kind || a[i].first != b[i].first)
            return false;
    return true;
}

// 13 ticks in blocks of 4 and 5 events in blocks of 2, interleaved as the recorder writes
// them: 7 blocks, about 3.5 KB.
std::size_t write_small(const std::string& path, const std::string& json) {
    RecordingWriter w(4, 2);
    REQUIRE(w.open(path, json));
    for (std::uint64_t i = 0; i < 13; ++i) {
        TickRecord t;
        t.tick = i;
        t.x1 = 0.125 * static_cast<double>(i);
        REQUIRE(w.append(t));
        if (i % 3 == 0) REQUIRE(w.append(make_event(i, EventKind::Note, "event " + std::to_string(i))));
    }
    REQUIRE(w.close());
    return 8 + 16 + json.size() + 4;
}

}  // namespace

TEST_CASE("a recording cut at every byte offset reads as its complete prefix of blocks, or not at all",
          "[recording][fuzz]") {
    TempFile f("whole"), cut("cut");
    const std::size_t header = write_small(f.path, R"({"rate_hz":1000})");
    const auto bytes = read_bytes(f.path);
    const Read whole = read_all(f.path);
    REQUIRE(whole.blocks.size() == 7);
    REQUIRE(whole.status.tail == TailState::Clean);

    for (std::size_t n = 0; n <= bytes.size(); ++n) {
        write_bytes(cut.path, bytes, n);
        INFO("cut at " << n << " of " << bytes.size());
        const Read r = read_all(cut.path);
        if (n < header) {  // a cut header: a clear refusal, never a crash
            REQUIRE_FALSE(r.opened);
            REQUIRE_FALSE(r.error.empty());
            continue;
        }
        REQUIRE(r.opened);
        std::vector<BlockAt> prefix;
        std::uint64_t boundary = header;
        for (const auto& b : whole.blocks)
            if (b.end <= n) {
                prefix.push_back(b);
                boundary = b.end;
            }
        REQUIRE(same_blocks(r.blocks, prefix));
        REQUIRE(r.status.gaps.empty());
        REQUIRE(r.status.tail_offset == boundary);
        REQUIRE(r.status.tail == (n == boundary ? TailState::Clean : TailState::Torn));
    }
}

TEST_CASE("flipping any single byte of block k loses block k and nothing else", "[recording][fuzz]") {
    TempFile f("whole"), bad("flipped");
    const std::size_t header = write_small(f.path, "{}");
    const auto bytes = read_bytes(f.path);
    const Read whole = read_all(f.path);
    REQUIRE(whole.blocks.size() == 7);

    // Every byte flipped once, the patterns (low bit, high bit, all bits) taking turns.
    const unsigned char flips[] = {0x01, 0x80, 0xFF};
    for (std::size_t at = 0; at < bytes.size(); ++at) {
        {
            const unsigned char x = flips[at % 3];
            auto copy = bytes;
            copy[at] ^= x;
            write_bytes(bad.path, copy, copy.size());
            INFO("byte " << at << " ^ " << int{x});
            const Read r = read_all(bad.path);
            if (at < header) {  // the file header has its own CRC: a clear refusal
                REQUIRE_FALSE(r.opened);
                REQUIRE_FALSE(r.error.empty());
                continue;
            }
            REQUIRE(r.opened);
            std::size_t k = 0;
            while (whole.blocks[k].end <= at) ++k;
            std::vector<BlockAt> want = whole.blocks;
            want.erase(want.begin() + static_cast<std::ptrdiff_t>(k));
            REQUIRE(same_blocks(r.blocks, want));
            const BlockAt& lost = whole.blocks[k];
            if (k + 1 < whole.blocks.size()) {
                REQUIRE(r.status.tail == TailState::Clean);
                REQUIRE(r.status.gaps.size() == 1);
                REQUIRE(r.status.gaps[0].offset == lost.offset);
                REQUIRE(r.status.gaps[0].bytes == lost.end - lost.offset);
            } else {  // the last block: nothing after it to resync at
                REQUIRE(r.status.tail == TailState::Corrupt);
                REQUIRE(r.status.tail_offset == lost.offset);
                REQUIRE(r.status.gaps.empty());
            }
        }
    }
}

TEST_CASE("the reader resyncs across damaged regions longer than its scan window", "[recording][resync]") {
    TempFile f("whole"), bad("garbage");
    write_small(f.path, "{}");
    const auto bytes = read_bytes(f.path);
    const Read whole = read_all(f.path);
    const BlockAt b2 = whole.blocks[2];
    std::mt19937 rng(12345);
    // Around the 64 KiB window's boundaries the next block's magic straddles two reads.
    for (const std::size_t len : {1u, 2u, 3u, 5u, 65530u, 65531u, 65532u, 65533u, 65534u, 65535u, 65536u,
                                  65537u, 131066u, 131067u, 131068u, 200003u}) {
        // Block 2 is replaced by `len` bytes of garbage; everything else is intact.
        std::vector<unsigned char> damaged(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(b2.offset));
        for (std::size_t i = 0; i < len; ++i) damaged.push_back(static_cast<unsigned char>(rng() % 0x53));
        damaged.insert(damaged.end(), bytes.begin() + static_cast<std::ptrdiff_t>(b2.end), bytes.end());
        write_bytes(bad.path, damaged, damaged.size());
        INFO("garbage of " << len << " bytes");
        const Read r = read_all(bad.path);
        REQUIRE(r.opened);
        REQUIRE(r.blocks.size() == whole.blocks.size() - 1);
        REQUIRE(r.blocks[2].first == whole.blocks[3].first);
        REQUIRE(r.blocks[2].offset == b2.offset + len);
        REQUIRE(r.status.tail == TailState::Clean);
        REQUIRE(r.status.gaps.size() == 1);
        REQUIRE(r.status.gaps[0].offset == b2.offset);
        REQUIRE(r.status.gaps[0].bytes == len);
        REQUIRE(r.status.gaps[0].reason == "bad block magic");
    }
}

TEST_CASE("garbage then a torn block at the end: a gap, then a torn tail at that block", "[recording][resync]") {
    TempFile f("whole"), bad("garbage-torn");
    write_small(f.path, "{}");
    const auto bytes = read_bytes(f.path);
    const Read whole = read_all(f.path);
    const BlockAt last = whole.blocks.back(), before = whole.blocks[whole.blocks.size() - 2];
    // The second-to-last block's payload damaged, the last block cut short.
    auto damaged = bytes;
    damaged[before.offset + 20] ^= 0x55;
    write_bytes(bad.path, damaged, last.end - 3);
    const Read r = read_all(bad.path);
    REQUIRE(r.blocks.size() == whole.blocks.size() - 2);
    REQUIRE(r.status.gaps.size() == 1);
    REQUIRE(r.status.gaps[0].offset == before.offset);
    REQUIRE(r.status.gaps[0].bytes == before.end - before.offset);
    REQUIRE(r.status.tail == TailState::Torn);
    REQUIRE(r.status.tail_offset == last.offset);
}
