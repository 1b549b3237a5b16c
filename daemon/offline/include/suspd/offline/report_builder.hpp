// The report made as a recording is read, or as a run records: one tick and one event at
// a time, so `suspd report` on a file and the report at the end of a live experiment are
// the same code and give the same figures.
#pragma once
#include <memory>
#include <string>
#include <string_view>

#include "suspd/offline/report.hpp"
#include "suspd/recording/recording.hpp"

namespace suspd::daemon {

// Contract: every event is added before the ticks at or after its tick (an event applies
// from its tick on: a `window start` at tick k includes tick k, a `window end` at tick k
// excludes it). Events may come in any order among themselves; ticks in recording order.
// analyse_recording meets the contract by reading a file's events first; a live caller by
// adding each event as it happens, before the ticks that follow it.
// \note Not real-time: allocates (segments, traces, the events waiting for their tick).
class ReportBuilder {
public:
    // header_json: the recording's header (its config gives rate, channels, weighting,
    // rattle space, tyre); a header that says little gives defaults and warnings. Throws
    // std::invalid_argument for an unknown opt.weighting, or a rate no weighting can take.
    ReportBuilder(std::string path, std::string_view header_json, const ReportOptions& opt = {});
    ~ReportBuilder();
    ReportBuilder(ReportBuilder&&) noexcept;
    ReportBuilder& operator=(ReportBuilder&&) noexcept;
    ReportBuilder(const ReportBuilder&) = delete;
    ReportBuilder& operator=(const ReportBuilder&) = delete;

    void add_event(const EventRecord& e);
    void add_tick(const TickRecord& t);
    // The report of what was added (events after the last tick apply first). Once: the
    // builder is spent after it.
    RecordingReport finish();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace suspd::daemon
