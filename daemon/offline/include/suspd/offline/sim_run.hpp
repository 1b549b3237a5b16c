// Offline runs of a scenario through the same per-tick pipeline the daemon runs.
#pragma once
#include <iosfwd>
#include <string>
#include <vector>

#include "suspd/config/scenario.hpp"
#include "suspd/control/metrics.hpp"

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

// Runs one controller over the whole scenario. `trace` (may be null) receives a CSV row
// per tick. Deterministic: the same scenario gives the same bytes.
SimRunResult run_scenario(const config::Scenario& sc, control::ControllerKind kind, std::ostream* trace);

// Runs every controller of the scenario, in parallel threads when there are cores for it.
// trace_dir empty: no traces; else one CSV per controller, trace_dir/<scenario>-<controller>.csv.
std::vector<SimRunResult> run_all(const config::Scenario& sc, const std::string& trace_dir);

const char* trace_header() noexcept;

}  // namespace suspd::daemon
