// Offline runs of a scenario through the same per-tick pipeline the daemon runs.
#pragma once
#include <iosfwd>
#include <string>
#include <vector>

#include "suspd/config/scenario.hpp"
#include "suspd/control/metrics.hpp"
#include "suspd/recording/recording.hpp"
#include "suspd/sim/road.hpp"

namespace suspd::daemon {

struct SimRunResult {
    control::ControllerKind kind{};
    control::Metrics metrics{};
    long ticks = 0;
    bool plant_failed = false;     // the plant went non-finite
    double fail_time = 0.0;        // s, when
    std::string fail_state;        // which state ("x2", ...)
    std::string fault;             // supervisor fault latched during the run, if any
    double fault_time = 0.0;
};

// What a run may do beside its metrics.
struct SimRunExtras {
    std::shared_ptr<const sim::Road> road;  // instead of the scenario's (sim --road-from)
    RecordingWriter* record = nullptr;      // open: every tick goes here (sim --record)
};

// Runs one controller over the whole scenario. `trace` (may be null) receives a CSV row
// per tick. Deterministic: the same scenario gives the same bytes.
SimRunResult run_scenario(const config::Scenario& sc, control::ControllerKind kind, std::ostream* trace,
                          const SimRunExtras& extras = {});

// Runs every controller of the scenario, in parallel threads when there are cores for it.
// trace_dir empty: no traces; else one CSV per controller, trace_dir/<scenario>-<controller>.csv.
std::vector<SimRunResult> run_all(const config::Scenario& sc, const std::string& trace_dir,
                                  const SimRunExtras& extras = {});

// The header of a `suspd sim --record` recording (origin "sim"): the scenario's text and
// the overrides it was loaded with, the gains in force (exact), the simulated card's
// calibration, so `suspd replay` rebuilds the same pipeline (docs/recording.md).
std::string sim_recording_header(const config::Scenario& sc, control::ControllerKind kind,
                                 const std::vector<config::Override>& sets);

// The road plate's measured position of a recording as a road: t from its first tick,
// zr = x_road (m, zeroed at rest). Throws std::runtime_error: not a recording, fewer than
// two ticks, time not increasing, or a road that never moves (no road channel).
std::shared_ptr<const sim::Road> road_from_recording(const std::string& path, double* duration_s);

const char* trace_header() noexcept;

}  // namespace suspd::daemon
