// The recording file format: CRC-32, event records, names.
#include "suspd/recording/recording.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cstddef>
#include <cstring>
#include <ostream>
#include <system_error>

namespace suspd::daemon {

// Records go to disk as the host's bytes: the header carries their sizes, and this
// pins the layout the format version stands for. If one of these fires, TickRecord
// changed: bump kFormatVersion (old files then refuse to open instead of misreading).
static_assert(std::endian::native == std::endian::little, "the format is little-endian");
static_assert(kFormatVersion == 3 && sizeof(TickRecord) == 176, "TickRecord layout changed: bump kFormatVersion");
static_assert(sizeof(EventRecord) == 136);
// Version 2 is read by widening: its 168-byte record must be exactly what precedes road_cmd.
static_assert(offsetof(TickRecord, road_cmd) == kTickRecordBytesV2, "version 2's record is no longer a prefix");

// CRC-32 by zlib (the same IEEE polynomial and convention, crc32(0, ...) of "123456789" is
// 0xCBF43926): a byte-wise table made reading a recording CRC-bound (84 % of a replay's
// time; zlib's braided code is several times faster) and zlib is in every Debian system.
std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc) noexcept {
    const auto* p = static_cast<const Bytef*>(data);
    uLong c = crc;
    while (n > 0) {  // zlib takes uInt lengths
        const uInt chunk = n > (1u << 30) ? (1u << 30) : static_cast<uInt>(n);
        c = ::crc32(c, p, chunk);
        p += chunk;
        n -= chunk;
    }
    return static_cast<std::uint32_t>(c);
}

int json_depth(std::string_view json) noexcept {
    int depth = 0, deepest = 0;
    bool in_string = false, escaped = false;
    for (const char c : json) {
        if (in_string) {
            if (escaped) escaped = false;
            else if (c == '\\') escaped = true;
            else if (c == '"') in_string = false;
            continue;
        }
        if (c == '"') in_string = true;
        else if (c == '[' || c == '{') deepest = std::max(deepest, ++depth);
        else if ((c == ']' || c == '}') && depth > 0) --depth;
    }
    return deepest;
}

const char* to_string(EventKind k) noexcept {
    switch (k) {
        case EventKind::Note: return "note";
        case EventKind::GainChange: return "gain_change";
        case EventKind::StateChange: return "state_change";
        case EventKind::Fault: return "fault";
        case EventKind::RecordStart: return "record_start";
        case EventKind::RecordStop: return "record_stop";
        case EventKind::Experiment: return "experiment";
    }
    return "unknown";
}

const char* to_string(TailState t) noexcept {
    switch (t) {
        case TailState::Clean: return "clean";
        case TailState::Torn: return "torn";
        case TailState::Corrupt: return "corrupt";
    }
    return "unknown";
}

EventRecord make_event(std::uint64_t tick, EventKind kind, std::string_view text) noexcept {
    EventRecord e;
    e.tick = tick;
    e.kind = kind;
    const std::size_t n = std::min(text.size(), EventRecord::kTextSize - 1);  // keep the NUL
    std::memcpy(e.text, text.data(), n);
    return e;
}

std::string_view event_text(const EventRecord& e) noexcept {
    const void* nul = std::memchr(e.text, '\0', EventRecord::kTextSize);
    const std::size_t n = nul ? static_cast<std::size_t>(static_cast<const char*>(nul) - e.text)
                              : EventRecord::kTextSize;
    return {e.text, n};
}

}  // namespace suspd::daemon
