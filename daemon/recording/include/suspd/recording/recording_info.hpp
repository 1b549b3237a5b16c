// `suspd recording info`: what a recording holds, read from any file without trusting it.
// A file that is no recording says why; a damaged one still yields everything readable.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "suspd/recording/recording.hpp"

namespace suspd::daemon {

// Something that happened at a tick: an event record ("event"), or a change the tick
// records themselves show ("ticks": state transitions, faults with their cause,
// controller changes). Faults are latched in the tick, not written as events.
struct InfoEvent {
    std::uint64_t tick = 0;
    std::string kind;    // an EventKind name, or "state", "fault", "controller"
    std::string text;
    std::string source;  // "event" or "ticks"
};

// Tick numbers absent between two consecutive tick records (drops, lost or damaged blocks).
struct TickGap {
    std::uint64_t after_tick = 0;
    std::uint64_t missing = 0;
};

struct RecordingInfo {
    std::string path;
    bool recording = false;  // false: error says why it is not one (nothing else is set)
    std::string error;
    std::uint32_t format_version = 0;
    // From the header JSON; empty (rate 0) when absent or not of the expected type.
    bool header_json_ok = false;
    std::string header_error;
    std::string suspd_version, build, backend, start_time, controller;
    double rate_hz = 0.0;
    // Ticks.
    std::uint64_t ticks = 0, first_tick = 0, last_tick = 0;
    std::int64_t first_t_ns = 0, last_t_ns = 0;
    std::uint64_t missed_slots = 0;   // sum of the ticks' `missed`
    std::uint64_t out_of_order = 0;   // tick records whose number does not exceed the previous one
    std::uint64_t missing_ticks = 0;  // sum over tick_gaps
    std::vector<TickGap> tick_gaps;
    std::uint64_t tick_gaps_not_listed = 0;
    // Events, in tick order (a stable merge of both sources).
    std::uint64_t event_records = 0;
    std::vector<InfoEvent> events;
    std::uint64_t events_not_listed = 0;
    // The reader's view of the file.
    ReadStatus status;
    // Clean tail, no gaps, a header that parses, and no tick missing or out of order.
    bool intact() const noexcept;
    double duration_s() const noexcept;  // from the first to the last tick's deadline
};

// Lists are bounded (a hostile file cannot make them grow without end): beyond this many
// entries each, only counts.
inline constexpr std::size_t kInfoMaxListed = 1000;

RecordingInfo summarize_recording(const std::string& path);

// The JSON `suspd recording info --json` prints (keys: docs/recording.md).
nlohmann::json info_json(const RecordingInfo& info);
// The text it prints without --json.
std::string info_text(const RecordingInfo& info);

}  // namespace suspd::daemon
