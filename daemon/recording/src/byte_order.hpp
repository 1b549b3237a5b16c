// Byte-level helpers the recording writer and reader share (little-endian fields).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <system_error>

#include "suspd/recording/recording.hpp"

namespace suspd::daemon::detail {

inline void put_u16(unsigned char* p, std::uint16_t v) noexcept {
    p[0] = static_cast<unsigned char>(v);
    p[1] = static_cast<unsigned char>(v >> 8);
}
inline void put_u32(unsigned char* p, std::uint32_t v) noexcept {
    for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}
inline std::uint16_t get_u16(const unsigned char* p) noexcept {
    return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::uint32_t get_u32(const unsigned char* p) noexcept {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
    return v;
}

inline std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

// A known kind's record size in a file whose tick records are tick_bytes long (0: unknown kind).
inline std::size_t record_size(BlockKind k, std::size_t tick_bytes) noexcept {
    switch (k) {
        case BlockKind::Ticks: return tick_bytes;
        case BlockKind::Events: return sizeof(EventRecord);
    }
    return 0;
}

}  // namespace suspd::daemon::detail
