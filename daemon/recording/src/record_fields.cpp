// The record field tables, built from the structs themselves and pinned to them.
#include "suspd/recording/record_fields.hpp"

#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>

#include "suspd/control/types.hpp"
#include "suspd/drivers/daq.hpp"
#include "suspd/recording/recording.hpp"

namespace suspd::daemon {

namespace {

template <class T>
constexpr std::string_view type_name() {
    if constexpr (std::is_enum_v<T>) return type_name<std::underlying_type_t<T>>();
    else if constexpr (std::is_same_v<T, std::uint8_t>) return "uint8";
    else if constexpr (std::is_same_v<T, std::uint32_t>) return "uint32";
    else if constexpr (std::is_same_v<T, std::uint64_t>) return "uint64";
    else if constexpr (std::is_same_v<T, std::int64_t>) return "int64";
    else if constexpr (std::is_same_v<T, float>) return "float32";
    else if constexpr (std::is_same_v<T, double>) return "float64";
    else static_assert(!sizeof(T), "a record field of a type the header cannot name");
}

// One member, or element I of an array member (named member + I, as the CSV columns are).
#define SUSPD_FIELD(S, m, unit) \
    RecordField { #m, type_name<decltype(S::m)>(), offsetof(S, m), sizeof(S::m), unit }
#define SUSPD_ELEMENT(S, m, i, unit)                                                          \
    RecordField {                                                                             \
        #m #i, type_name<std::remove_extent_t<decltype(S::m)>>(), offsetof(S, m) + (i) * sizeof(S::m[0]), \
            sizeof(S::m[0]), unit                                                             \
    }

constexpr std::array<RecordField, kTickFieldCount> kTick = {
    SUSPD_FIELD(TickRecord, tick, "-"),           SUSPD_FIELD(TickRecord, t_ns, "ns"),
    SUSPD_ELEMENT(TickRecord, counter, 0, "count"), SUSPD_ELEMENT(TickRecord, counter, 1, "count"),
    SUSPD_ELEMENT(TickRecord, ai, 0, "code"),     SUSPD_ELEMENT(TickRecord, ai, 1, "code"),
    SUSPD_ELEMENT(TickRecord, ai, 2, "code"),     SUSPD_ELEMENT(TickRecord, ai, 3, "code"),
    SUSPD_FIELD(TickRecord, x_chassis, "m"),      SUSPD_FIELD(TickRecord, x_wheel, "m"),
    SUSPD_FIELD(TickRecord, x_road, "m"),         SUSPD_FIELD(TickRecord, acc, "m/s^2"),
    SUSPD_FIELD(TickRecord, x1, "m"),             SUSPD_FIELD(TickRecord, x2, "m/s"),
    SUSPD_FIELD(TickRecord, x3, "m"),             SUSPD_FIELD(TickRecord, x4, "m/s"),
    SUSPD_FIELD(TickRecord, d1hat, "m/s"),        SUSPD_FIELD(TickRecord, d2hat, "m/s^2"),
    SUSPD_FIELD(TickRecord, S, "m/s"),            SUSPD_FIELD(TickRecord, u_cmd, "V"),
    SUSPD_FIELD(TickRecord, u_out, "V"),          SUSPD_FIELD(TickRecord, latency_us, "us"),
    SUSPD_FIELD(TickRecord, compute_us, "us"),    SUSPD_FIELD(TickRecord, state, "enum"),
    SUSPD_FIELD(TickRecord, controller, "enum"),  SUSPD_FIELD(TickRecord, fault, "enum"),
    SUSPD_FIELD(TickRecord, daq_status, "enum"),  SUSPD_FIELD(TickRecord, overruns, "count"),
    SUSPD_FIELD(TickRecord, saturated, "flag"),   SUSPD_FIELD(TickRecord, missed, "count"),
    SUSPD_FIELD(TickRecord, road_cmd, "m"),
};

constexpr std::array<RecordField, 3> kEvent = {
    SUSPD_FIELD(EventRecord, tick, "-"),
    SUSPD_FIELD(EventRecord, kind, "enum"),
    RecordField{"text", "char[120]", offsetof(EventRecord, text), sizeof(EventRecord::text), "-"},
};
#undef SUSPD_FIELD
#undef SUSPD_ELEMENT

// How many initializers an aggregate takes (array members count element by element):
// a member added to TickRecord, even into padding, changes it, and the table must follow.
struct AnyValue {
    template <class T>
    constexpr operator T() const noexcept { return T{}; }
};
template <class T, std::size_t... I>
constexpr bool takes(std::index_sequence<I...>) {
    return requires { T{(void(I), AnyValue{})...}; };
}
template <class T, std::size_t N = 0>
constexpr std::size_t initializer_count() {
    if constexpr (!takes<T>(std::make_index_sequence<N + 1>{})) return N;
    else return initializer_count<T, N + 1>();
}

// Rows in memory order, none overlapping the next, the last ending where the struct does
// (alignment padding only: 3 bytes after `saturated`).
template <std::size_t N>
constexpr std::size_t tiled_bytes(const std::array<RecordField, N>& f, std::size_t record_size) {
    std::size_t covered = 0;
    for (std::size_t i = 0; i < N; ++i) {
        if (i + 1 < N && f[i].offset + f[i].size > f[i + 1].offset) return 0;
        covered += f[i].size;
    }
    return f[N - 1].offset + f[N - 1].size <= record_size ? covered : 0;
}

static_assert(initializer_count<TickRecord>() == kTickFieldCount, "a TickRecord member without a row here");
static_assert(initializer_count<EventRecord>() == 2 + 7 + EventRecord::kTextSize,
              "an EventRecord member without a row here (reserved and text count per byte)");
static_assert(tiled_bytes(kTick, sizeof(TickRecord)) == sizeof(TickRecord) - 3, "rows out of order or overlapping");
static_assert(kEvent[2].offset + kEvent[2].size == sizeof(EventRecord));

// The layout format version 3 stands for, written out: if this fires, TickRecord moved
// a field, and kFormatVersion must be bumped (see recording.hpp). Version 2 is the same
// rows without the last (road_cmd at 168): the reader widens its records on that promise.
constexpr std::size_t kVersion3Offsets[kTickFieldCount] = {0,   8,   16,  20,  24,  28,  32,  36,  40,  48,
                                                           56,  64,  72,  80,  88,  96,  104, 112, 120, 128,
                                                           136, 144, 148, 152, 153, 154, 155, 156, 160, 164,
                                                           168};
constexpr bool matches_version3() {
    for (std::size_t i = 0; i < kTickFieldCount; ++i)
        if (kTick[i].offset != kVersion3Offsets[i]) return false;
    return true;
}
static_assert(kFormatVersion == 3 && matches_version3(), "TickRecord layout changed: bump kFormatVersion");
static_assert(kTick[kTickFieldCount - 1].offset == kTickRecordBytesV2 &&
                  kTick[kTickFieldCount - 2].offset + kTick[kTickFieldCount - 2].size == kTickRecordBytesV2,
              "version 2's record must be version 3's without its last row");

// The names of an enum's codes 0, 1, ... up to the first its to_string does not know.
template <class E, class F>
nlohmann::json names(F&& name_of, std::string_view unknown) {
    nlohmann::json j = nlohmann::json::array();
    for (int i = 0; i < 256; ++i) {
        const std::string_view n = name_of(static_cast<E>(i));
        if (n == unknown) break;
        j.push_back(std::string(n));
    }
    return j;
}

template <std::size_t N>
nlohmann::json fields_json(const std::array<RecordField, N>& fields) {
    nlohmann::json a = nlohmann::json::array();
    for (const RecordField& f : fields)
        a.push_back({{"name", std::string(f.name)},
                     {"type", std::string(f.type)},
                     {"offset", f.offset},
                     {"size", f.size},
                     {"unit", std::string(f.unit)}});
    return a;
}

}  // namespace

const std::array<RecordField, kTickFieldCount>& tick_fields() noexcept { return kTick; }
const std::array<RecordField, 3>& event_fields() noexcept { return kEvent; }

nlohmann::json record_layout_json() {
    nlohmann::json tick = {{"size", sizeof(TickRecord)}, {"fields", fields_json(kTick)}};
    auto values = [&tick](std::string_view field, nlohmann::json v) {
        for (auto& f : tick["fields"])
            if (f["name"] == field) f["values"] = std::move(v);
    };
    values("state", names<LoopState>([](LoopState s) { return to_string(s); }, "?"));
    values("fault", names<FaultCause>([](FaultCause c) { return to_string(c); }, "?"));
    values("controller",
           names<control::ControllerKind>([](control::ControllerKind k) { return control::to_string(k); }, "unknown"));
    values("daq_status", names<drivers::Status>([](drivers::Status s) { return drivers::to_string(s); }, "unknown"));
    nlohmann::json event = {{"size", sizeof(EventRecord)},
                            {"fields", fields_json(kEvent)},
                            {"kinds", names<EventKind>([](EventKind k) { return to_string(k); }, "unknown")}};
    return {{"tick_record", std::move(tick)}, {"event_record", std::move(event)}};
}

}  // namespace suspd::daemon
