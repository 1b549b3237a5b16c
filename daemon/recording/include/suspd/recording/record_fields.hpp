// The on-disk records described field by field: the one table every recording's header
// lists (so a reader in another language decodes ticks from the header alone), and the
// table docs/recording.md is checked against. static_asserts in record_fields.cpp pin
// every row to the struct (offsetof, sizeof, type), so the table cannot drift from it.
#pragma once
#include <array>
#include <cstddef>
#include <string_view>

#include <nlohmann/json.hpp>

namespace suspd::daemon {

struct RecordField {
    std::string_view name;  // as the CSV export names the column (arrays: counter0, ai3)
    std::string_view type;  // uint8 uint32 uint64 int64 float32 float64 (little-endian), char[N]
    std::size_t offset;     // byte offset in the record
    std::size_t size;       // bytes
    std::string_view unit;  // SI unit, "count", "code", "enum", "flag", "-" (a number without unit)
};

inline constexpr std::size_t kTickFieldCount = 31;
// Version 2's tick record held the first 30 of them (all but road_cmd).
inline constexpr std::size_t kTickFieldCountV2 = 30;
// TickRecord's fields in memory order.
const std::array<RecordField, kTickFieldCount>& tick_fields() noexcept;
// EventRecord's: tick, kind, text.
const std::array<RecordField, 3>& event_fields() noexcept;

// {"tick_record": {"size", "fields": [{"name","type","offset","size","unit"[, "values"]}]},
//  "event_record": {"size", "fields": [...], "kinds": [...]}}; an enum field's "values"
// names its codes in order (state 0 = "IDLE", ...).
nlohmann::json record_layout_json();

}  // namespace suspd::daemon
