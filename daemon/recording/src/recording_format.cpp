// The recording file format: CRC-32, event records, names.
#include "suspd/recording/recording.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <ostream>
#include <system_error>

namespace suspd::daemon {

// Records go to disk as the host's bytes: the header carries their sizes, and this
// pins the layout the format version stands for. If one of these fires, TickRecord
// changed: bump kFormatVersion (old files then refuse to open instead of misreading).
static_assert(std::endian::native == std::endian::little, "the format is little-endian");
static_assert(sizeof(TickRecord) == 168, "TickRecord layout changed: bump kFormatVersion");
static_assert(sizeof(EventRecord) == 136);

namespace {

// ---- CRC-32 table, built at compile time from the reflected polynomial.
constexpr std::array<std::uint32_t, 256> make_crc_table() {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
        std::uint32_t c = i;
        for (int k = 0; k < 8; ++k) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
        t[i] = c;
    }
    return t;
}
constexpr auto kCrcTable = make_crc_table();


}  // namespace


std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc) noexcept {
    const auto* p = static_cast<const unsigned char*>(data);
    crc = ~crc;
    for (std::size_t i = 0; i < n; ++i) crc = kCrcTable[(crc ^ p[i]) & 0xFFu] ^ (crc >> 8);
    return ~crc;
}

const char* to_string(EventKind k) noexcept {
    switch (k) {
        case EventKind::Note: return "note";
        case EventKind::GainChange: return "gain_change";
        case EventKind::StateChange: return "state_change";
        case EventKind::Fault: return "fault";
        case EventKind::RecordStart: return "record_start";
        case EventKind::RecordStop: return "record_stop";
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
