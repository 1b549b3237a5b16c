// The JSON the daemon speaks about itself: gains, the loop's snapshot (suspctl status),
// the run's figures (--stats-json) and the recording header. Off the loop only.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "suspd/config/daemon_config.hpp"
#include "suspd/control/types.hpp"
#include "suspd/drivers/daq.hpp"
#include "suspd/realtime/histogram.hpp"
#include "suspd/realtime/loop_messages.hpp"
#include "suspd/recording/header_json.hpp"
#include "suspd/recording/recorder.hpp"

namespace suspd::daemon {

// {"count","min_us","mean_us","p99_us","p999_us","max_us"} (status; found by ADL).
void to_json(nlohmann::json& j, const LatencyFigures& f);
// {"min","mean","p99","p999","max"} (--stats-json).
nlohmann::json figures_brief_json(const LatencyFigures& f);

// state, tick, rate_hz, zeroed, controller, latency, overruns, missed_ticks, drops,
// valve_v, last_fault, road_cmd (m), road_servo, experiment (experiment_progress_json). The
// gains in force are added by the caller (they live in LoopCommands), as are the
// experiment's name, file, recording and report.
nlohmann::json snapshot_json(const LoopSnapshot& s, double rate_hz);

// What the loop says of its experiment: {"active", "segment", "segments", "rep",
// "controller", "phase", "phase_progress", "progress" (fractions, 0..1), "end":
// {"reason", "fault", "segment"} | null}. Segment, rep and controller are null while none
// has begun; end is null until an experiment has ended (fault: null unless it was one).
nlohmann::json experiment_progress_json(const ExperimentProgress& p);

// {"write_errors", "lost_ticks", "lost_events", "failing", "syncs", "sync_errors",
//  "last_sync_ok", "last_error"}: a disk filling up shows here (and as recording events).
nlohmann::json recorder_health_json(const RecorderHealth& h);

// The header every recording of this run carries (docs/recording.md lists its keys):
// version and build, start time, backend, rate, controller, the effective config and
// gains, the DAQ's calibration (when `slots` is given) and the record layouts. A
// recording started later (`record start`) refreshes start_time, controller and gains.
nlohmann::json recording_header(const config::DaemonConfig& cfg, const std::string& backend,
                                const drivers::AiSlots* slots = nullptr);

}  // namespace suspd::daemon
