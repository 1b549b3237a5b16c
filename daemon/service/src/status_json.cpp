#include "suspd/service/status_json.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <vector>

#include "suspd/control/gain_table.hpp"
#include "suspd/recording/record_fields.hpp"
#include "suspd/recording/build_info.hpp"

namespace suspd::daemon {

void to_json(nlohmann::json& j, const LatencyFigures& f) {
    j = nlohmann::json{{"count", f.count}, {"min_us", f.min_us},   {"mean_us", f.mean_us},
                       {"p99_us", f.p99_us}, {"p999_us", f.p999_us}, {"max_us", f.max_us}};
}

nlohmann::json figures_brief_json(const LatencyFigures& f) {
    return {{"min", f.min_us}, {"mean", f.mean_us}, {"p99", f.p99_us}, {"p999", f.p999_us}, {"max", f.max_us}};
}

nlohmann::json snapshot_json(const LoopSnapshot& s, double rate_hz) {
    nlohmann::json j;
    j["state"] = to_string(s.state);
    j["tick"] = s.tick;
    j["rate_hz"] = rate_hz;
    j["zeroed"] = s.zeroed;
    j["controller"] = control::to_string(s.controller);
    j["latency_us"] = s.latency;
    j["compute_us"] = s.compute;
    j["overruns"] = s.overruns;
    j["missed_ticks"] = s.missed;
    j["drops"] = s.drops;
    j["valve_v"] = s.u_out;
    if (s.fault != FaultCause::None)
        j["last_fault"] = {{"cause", to_string(s.fault)}, {"tick", s.fault_tick}};
    else
        j["last_fault"] = nullptr;
    j["road_cmd"] = s.road_cmd;
    j["road_servo"] = s.road_servo;
    j["experiment"] = experiment_progress_json(s.experiment);
    return j;
}

nlohmann::json experiment_progress_json(const ExperimentProgress& p) {
    nlohmann::json j;
    j["active"] = p.active;
    const bool begun = p.segment > 0;
    j["segment"] = begun ? nlohmann::json(p.segment) : nlohmann::json(nullptr);
    j["segments"] = p.segments;
    j["rep"] = begun ? nlohmann::json(p.rep) : nlohmann::json(nullptr);
    j["controller"] = begun ? nlohmann::json(control::to_string(p.controller)) : nlohmann::json(nullptr);
    j["phase"] = to_string(p.phase);
    j["phase_progress"] = p.phase_fraction;
    j["progress"] = p.fraction;
    const bool ended = p.end_reason != nullptr && p.end_reason[0] != '\0';
    if (ended)
        j["end"] = {{"reason", p.end_reason},
                    {"fault", p.end_fault != FaultCause::None ? nlohmann::json(to_string(p.end_fault))
                                                              : nlohmann::json(nullptr)},
                    {"segment", p.end_segment}};
    else
        j["end"] = nullptr;
    return j;
}

nlohmann::json recorder_health_json(const RecorderHealth& h) {
    return {{"write_errors", h.write_errors}, {"lost_ticks", h.lost_ticks},   {"lost_events", h.lost_events},
            {"failing", h.failing},           {"syncs", h.syncs},             {"sync_errors", h.sync_errors},
            {"last_sync_ok", h.last_sync_ok}, {"last_error", h.last_error}};
}

nlohmann::json recording_header(const config::DaemonConfig& cfg, const std::string& backend,
                                const drivers::AiSlots* slots) {
    nlohmann::json j = {{"format", "suspd-recording"},
                        {"suspd_version", build_version()},
                        {"build", build_json()},
                        {"start_time", iso_utc_now()},
                        {"backend", backend},
                        {"rate_hz", cfg.loop.rate_hz},
                        {"controller", cfg.loop.controller},
                        {"config_file", cfg.file},
                        {"config_files", cfg.files},
                        {"config", cfg.text},
                        {"gains", gains_json(cfg.gains)}};
    if (slots != nullptr) j["daq"] = ai_slots_json(*slots);
    j.update(record_layout_json());
    return j;
}

}  // namespace suspd::daemon
