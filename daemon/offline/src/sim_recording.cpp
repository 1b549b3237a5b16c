// `suspd sim --record` (a simulated run as a recording) and `--road-from` (a recording's
// road as the simulated bench's road).
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "suspd/config/gains_text.hpp"
#include "suspd/config/plant_table.hpp"
#include "suspd/config/sim_bench.hpp"
#include "suspd/offline/replay.hpp"
#include "suspd/offline/sim_run.hpp"
#include "suspd/recording/build_info.hpp"
#include "suspd/recording/header_json.hpp"
#include "suspd/recording/record_fields.hpp"

namespace suspd::daemon {

namespace {

void flatten_gains(const nlohmann::json& j, const std::string& prefix, nlohmann::json& out) {
    for (const auto& [k, v] : j.items()) {
        const std::string key = prefix + "." + k;
        if (v.is_object())
            flatten_gains(v, key, out);
        else
            out.push_back(key + "=" + (v.is_string() ? v.get<std::string>() : v.dump()));
    }
}

}  // namespace

std::string sim_recording_header(const config::Scenario& sc, control::ControllerKind kind,
                                 const std::vector<config::Override>& sets) {
    std::ifstream in(sc.file, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) throw std::runtime_error(sc.file + ": cannot read the scenario for the header");
    nlohmann::json s = nlohmann::json::array();
    for (const auto& o : sets) s.push_back(o.key + "=" + o.value);
    // The plant in force, exactly: a plant file (--plant, the scenario's plant_file:) is not in
    // the scenario's text, and replay drops the scenario's plant_file: key.
    for (const config::PlantField& f : config::plant_fields()) {
        s.push_back("plant." + std::string(f.key) + "=" + config::number_text(f.get(sc.plant)));
    }
    // The gains in force last, exactly (a --gains file is not in the scenario's text).
    const nlohmann::json gains = gains_json(sc.gains);
    flatten_gains(gains, "gains", s);
    // The simulated card's calibration as the loop saw it (the ADC's nominal inverse).
    drivers::SimDaq probe(config::sim_daq_config(sc, sc.control_rate_hz), config::make_road(config::RoadSpec{}));
    probe.open(config::sim_channel_map(sc));
    nlohmann::json h = {{"format", "suspd-recording"},
                        {"origin", "sim"},
                        {"suspd_version", build_version()},
                        {"build", build_json()},
                        {"start_time", iso_utc_now()},
                        {"backend", "sim"},
                        {"rate_hz", sc.control_rate_hz},
                        {"controller", control::to_string(kind)},
                        {"scenario", {{"name", sc.name}, {"file", sc.file}, {"text", text}, {"sets", s}}},
                        {"gains", gains},
                        {"daq", ai_slots_json(probe.ai_slots())}};
    h.update(record_layout_json());
    return h.dump();
}

std::shared_ptr<const sim::Road> road_from_recording(const std::string& path, double* duration_s) {
    RecordingReader rd;
    if (!rd.open(path)) throw std::runtime_error(rd.error());
    // A daemon's ticks before zeroing ends hold positions not yet zeroed: skip them.
    std::uint64_t skip = 0;
    try {
        const RecordedSetup setup = parse_recorded_setup(rd.header_json());
        if (setup.origin == "run") skip = static_cast<std::uint64_t>(std::max(0, plan_replay(setup, {}).map.zero_samples));
    } catch (const std::exception&) {  // no usable config: take every tick
    }
    std::vector<double> t, zr;
    std::int64_t t0 = 0;
    double lo = 0.0, hi = 0.0;
    std::uint64_t seen = 0;
    rd.for_each(
        [&](const TickRecord& r) {
            if (seen++ < skip) return;
            if (t.empty()) t0 = r.t_ns;
            // In double before subtracting: hostile times must not overflow int64.
            const double ts = (static_cast<double>(r.t_ns) - static_cast<double>(t0)) * 1e-9;
            if (!t.empty() && !(ts > t.back())) return;  // a repeated or stepped-back time: skip the tick
            if (!std::isfinite(r.x_road)) return;
            if (t.empty()) lo = hi = r.x_road;
            t.push_back(ts);
            zr.push_back(r.x_road);
            lo = std::min(lo, r.x_road);
            hi = std::max(hi, r.x_road);
        },
        {});
    if (t.size() < 2) throw std::runtime_error("fewer than two ticks with a road position");
    if (hi - lo == 0.0)
        throw std::runtime_error("the road position never moves (x_road is constant): no road channel in its channel map?");
    if (duration_s != nullptr) *duration_s = t.back();
    return std::shared_ptr<const sim::Road>(sim::make_sampled_road(std::move(t), std::move(zr)));
}

}  // namespace suspd::daemon
