// Shared by the experiment tests: the simulated bench's daemon config and a run that keeps
// every tick and mark.
#pragma once
#include <string>
#include <vector>

#include "suspd/config/daemon_config.hpp"
#include "suspd/config/experiment.hpp"
#include "suspd/offline/experiment_run.hpp"
#include "suspd/realtime/experiment_marks.hpp"

namespace suspd::test {

inline std::string source(const std::string& rel) { return std::string(SUSPD_SOURCE_DIR) + "/" + rel; }

// config/sim.yaml, with `sets` (KEY=VALUE).
inline config::DaemonConfig sim_config(const std::vector<std::string>& sets = {}) {
    std::vector<config::Override> o;
    for (const std::string& s : sets) o.push_back(config::parse_override(s));
    return config::load_daemon_config(source("config/sim.yaml"), o);
}

struct Run {
    daemon::ExperimentRunResult result;
    std::vector<daemon::TickRecord> ticks;
    std::vector<daemon::EventRecord> events;
    std::vector<daemon::Mark> marks;
    std::vector<std::uint64_t> mark_ticks;
};

inline Run run(const config::DaemonConfig& cfg, const config::ExperimentSpec& spec, const std::string& recording,
               std::uint64_t stop_at_tick = 0) {
    Run r;
    daemon::ExperimentRunOptions opt;
    opt.recording = recording;
    opt.stop_at_tick = stop_at_tick;
    opt.on_tick = [&](const daemon::TickRecord& t) { r.ticks.push_back(t); };
    opt.on_event = [&](const daemon::EventRecord& e) {
        r.events.push_back(e);
        if (auto m = daemon::parse_mark(daemon::event_text(e))) {
            r.marks.push_back(*m);
            r.mark_ticks.push_back(e.tick);
        }
    };
    r.result = daemon::run_experiment_sim(cfg, spec, opt);
    return r;
}

}  // namespace suspd::test
