// `suspd experiment FILE --backend sim`: an experiment on the simulated bench, flat out,
// through the same pipeline, road shaper and experiment sequencer the daemon's loop runs
// (suspctl experiment start), recorded like the daemon records it.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "suspd/config/daemon_config.hpp"
#include "suspd/config/experiment.hpp"
#include "suspd/offline/report.hpp"
#include "suspd/realtime/experiment_sequencer.hpp"
#include "suspd/recording/recording.hpp"

namespace suspd::daemon {

struct ExperimentRunOptions {
    std::string recording;  // the file to record into (created; an existing file is refused)
    // Every tick record and every event as they are made, in tick order, each event before
    // the tick it marks (the live report's feed; either may be empty).
    std::function<void(const TickRecord&)> on_tick;
    std::function<void(const EventRecord&)> on_event;
    // Sensors are zeroed at rest first, as the daemon does (channels.zero_samples); the
    // experiment starts once they are. At most this long is waited for that (s of sim time).
    double max_zeroing_s = 60.0;
    // > 0: ask the experiment to stop at this tick (as `suspctl experiment stop` would).
    std::uint64_t stop_at_tick = 0;
    // Build the report as the run goes (ReportBuilder: the code `suspd report` runs on the
    // file), with the figure's traces.
    bool live_report = true;
};

struct ExperimentRunResult {
    ExperimentProgress end;        // how it ended (end_reason, end_fault, end_segment)
    std::uint64_t ticks = 0;       // recorded
    double sim_seconds = 0.0;
    std::string recording;
    std::uint64_t lost_records = 0;  // the recording writer's losses (0 unless the disk failed)
    std::optional<RecordingReport> report;  // with live_report
};

// \note Not real-time. `cfg` is a daemon config with the sim backend (its channel map must
// have the road servo). Throws std::runtime_error / std::invalid_argument naming the cause
// (no road servo, a road the servo cannot play, a recording that cannot be created).
ExperimentRunResult run_experiment_sim(const config::DaemonConfig& cfg, const config::ExperimentSpec& spec,
                                       const ExperimentRunOptions& opt);

// The recording header of an experiment run: the daemon's header (recording_header) plus
// the experiment's name, file and text.
std::string experiment_recording_header(const config::DaemonConfig& cfg, const std::string& backend,
                                        const drivers::AiSlots* slots, const config::ExperimentSpec& spec);

}  // namespace suspd::daemon
