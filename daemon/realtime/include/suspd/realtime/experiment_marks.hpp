// The marks an experiment leaves in a recording (EventKind::Experiment events): one line
// of `word word key=value ...`, short enough for an event (119 bytes). The runner writes
// them in the loop (format_mark: no allocation); the report reads them back (parse_mark).
//
//   experiment start name=paper-exp-bump segments=3 repetitions=1
//   segment start n=1 of=3 rep=1 controller=passive road=bump
//   window start n=1          (the measured part of segment 1 begins at this event's tick)
//   window end n=1            (... and ends before this event's tick)
//   segment end n=1
//   experiment end reason=done|stopped|disarmed|fault|refused [fault=road_following] [n=2]
//                             (refused: a segment's controller could not be armed)
//
// Values are single words (no spaces, no '='); names that are not are written with '_'.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace suspd::daemon {

enum class MarkKind { ExperimentStart, SegmentStart, WindowStart, WindowEnd, SegmentEnd, ExperimentEnd };

// What a mark says; the fields a kind does not use stay empty / 0.
struct MarkView {
    MarkKind kind = MarkKind::ExperimentStart;
    int n = 0;                       // segment number, from 1 (segment/window marks; end: where it stopped)
    int of = 0;                      // segments in all (experiment start: `segments`)
    int rep = 0;                     // repetition of this segment, from 1 (experiment start: `repetitions`)
    std::string_view name;           // experiment start
    std::string_view controller;     // segment start: "passive", "smc", "smc-ndob"
    std::string_view road;           // segment start
    std::string_view reason;         // experiment end: "done", "stopped", "disarmed", "fault"
    std::string_view fault;          // experiment end with reason=fault: the cause's name
};

// Writes the mark's text into buf (NUL-terminated, cut to fit); returns its length.
// \note Real-time: no allocation (snprintf into the caller's buffer).
std::size_t format_mark(char* buf, std::size_t size, const MarkView& m) noexcept;

struct Mark {
    MarkKind kind = MarkKind::ExperimentStart;
    int n = 0, of = 0, rep = 0;
    std::string name, controller, road, reason, fault;
};
// The mark an event's text holds, or nothing when it is not one (any text: never throws).
std::optional<Mark> parse_mark(std::string_view text) noexcept;

}  // namespace suspd::daemon
