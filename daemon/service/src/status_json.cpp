#include "suspd/service/status_json.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <vector>

#include "suspd/control/gain_table.hpp"
#include "suspd/recording/record_fields.hpp"
#include "suspd/service/build_info.hpp"

namespace suspd::daemon {

void to_json(nlohmann::json& j, const LatencyFigures& f) {
    j = nlohmann::json{{"count", f.count}, {"min_us", f.min_us},   {"mean_us", f.mean_us},
                       {"p99_us", f.p99_us}, {"p999_us", f.p999_us}, {"max_us", f.max_us}};
}

nlohmann::json figures_brief_json(const LatencyFigures& f) {
    return {{"min", f.min_us}, {"mean", f.mean_us}, {"p99", f.p99_us}, {"p999", f.p999_us}, {"max", f.max_us}};
}

nlohmann::json gains_json(const control::Gains& g) {
    nlohmann::json j = nlohmann::json::object();
    for (const control::GainField& f : control::gain_fields()) {
        const double v = f.get(g);
        nlohmann::json value;
        switch (f.type) {
            case control::GainType::Number: value = v; break;
            case control::GainType::Flag: value = v != 0.0; break;
            case control::GainType::Choice: value = f.choices[static_cast<int>(v)]; break;
        }
        // "adaptive.kappa" nests as {"adaptive": {"kappa": …}}, as in the gains file.
        std::string pointer = std::string("/") + f.key;
        std::replace(pointer.begin(), pointer.end(), '.', '/');
        j[nlohmann::json::json_pointer(pointer)] = value;
    }
    return j;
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
    return j;
}

nlohmann::json recorder_health_json(const RecorderHealth& h) {
    return {{"write_errors", h.write_errors}, {"lost_ticks", h.lost_ticks},   {"lost_events", h.lost_events},
            {"failing", h.failing},           {"syncs", h.syncs},             {"sync_errors", h.sync_errors},
            {"last_sync_ok", h.last_sync_ok}, {"last_error", h.last_error}};
}

std::string iso_utc_now() {
    timespec ts{};
    ::clock_gettime(CLOCK_REALTIME, &ts);
    std::tm tm{};
    ::gmtime_r(&ts.tv_sec, &tm);
    char buf[40];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
    char out[48];
    std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>(ts.tv_nsec / 1'000'000));
    return out;
}

namespace {
const char* signal_name(drivers::AiSlots::Signal s) {
    switch (s) {
        case drivers::AiSlots::Signal::Chassis: return "chassis";
        case drivers::AiSlots::Signal::Wheel: return "wheel";
        case drivers::AiSlots::Signal::Road: return "road";
        case drivers::AiSlots::Signal::Accel: return "accel";
    }
    return "unknown";
}
}  // namespace

nlohmann::json ai_slots_json(const drivers::AiSlots& slots) {
    nlohmann::json a = nlohmann::json::array();
    for (int i = 0; i < slots.count && i < static_cast<int>(slots.signal.size()); ++i) {
        const auto k = static_cast<std::size_t>(i);
        const drivers::Poly& p = slots.to_volts[k];
        std::vector<double> c(p.c.begin(), p.c.begin() + std::clamp(p.order, 0, 3) + 1);
        a.push_back({{"slot", i},
                     {"signal", signal_name(slots.signal[k])},
                     {"to_volts", {{"origin", p.origin}, {"order", p.order}, {"coefficients", c}}}});
    }
    return {{"maxdata", slots.maxdata}, {"ai", std::move(a)}};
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
