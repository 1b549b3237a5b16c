// `suspd identify`: a recording as the inputs and measurements of an open-loop simulation.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>

#include "suspd/config/daemon_config.hpp"
#include "suspd/config/plant_table.hpp"
#include "suspd/config/scenario.hpp"
#include "suspd/offline/recorded_config.hpp"
#include "suspd/recording/recording.hpp"
#include "suspd/recording/replay_input.hpp"
#include "suspd/tuning/identify.hpp"

namespace suspd::tuning {
namespace {

// The run conditions of a scenario (plant_table bench = false, and the flag mass_weight).
void take_conditions(const sim::PlantParams& from, sim::PlantParams& to) {
    for (const config::PlantField& f : config::plant_fields())
        if (!f.bench) f.set(to, f.get(from));
    to.mass_weight = from.mass_weight;
}

AccelModel accel_of(const sim::SensorParams& s) {
    AccelModel a;
    a.corner_hz = s.ac_corner_hz;
    a.bias = s.accel_bias;
    a.range = s.accel_range;
    return a;
}

// What a scenario-backed recording says about its run.
void from_scenario(const config::Scenario& sc, IdentifyData& d) {
    take_conditions(sc.plant, d.conditions);
    d.accel = accel_of(sc.sensors);
    d.plant_rate_hz = sc.plant_rate_hz;
    if (!sc.faults.empty())
        d.notes.push_back("the run had scripted faults: ticks they corrupt are not excluded unless the read failed");
}

void from_origin_sim(const daemon::RecordedSetup& setup, IdentifyData& d) {
    const nlohmann::json& sc = setup.scenario;
    if (!sc.is_object() || !sc.contains("text") || !sc["text"].is_string())
        throw IdentifyInputError("header: origin sim but no scenario.text");
    config::ScenarioOptions so;
    if (sc.contains("sets") && sc["sets"].is_array())
        for (const auto& s : sc["sets"])
            if (s.is_string()) so.sets.push_back(config::parse_override(s.get<std::string>()));
    const config::Scenario scenario = daemon::load_recorded_scenario(sc["text"].get<std::string>(), so);
    from_scenario(scenario, d);
    d.notes.push_back("run conditions (mass_amp, mass_omega, d1_amp, d1_freq, u0) and the accelerometer model from the "
                      "recorded scenario '" + scenario.name + "' (sensors " + scenario.sensor_level + ")");
}

void from_origin_run(const daemon::RecordedSetup& setup, bool from_tick0, IdentifyData& d) {
    // A real bench has no scripted mass change or d1: those are the simulation's.
    d.conditions.mass_amp = 0.0;
    d.conditions.d1_amp = 0.0;
    d.accel = AccelModel{};
    d.accel.corner_hz = 0.5;  // the PCB 352C03 chain's AC coupling (MODEL.md §5)
    if (setup.config_text.empty()) {
        d.notes.push_back("no config in the header: valve bias 5 V, range 0..10 V, zero_samples 500 assumed");
        if (from_tick0) d.zero_window = 500;
        return;
    }
    config::DaemonConfig cfg;
    try {
        cfg = daemon::load_recorded_config(setup.config_text);
    } catch (const config::ConfigError&) {
        cfg = daemon::load_recorded_config(setup.config_text, {{"daq.backend", "comedi"}});
    }
    d.conditions.u0 = cfg.channels.valve.bias_v;
    d.conditions.u_min = cfg.channels.valve.v_min;
    d.conditions.u_max = cfg.channels.valve.v_max;
    if (from_tick0) d.zero_window = static_cast<std::size_t>(std::max(0, cfg.channels.zero_samples));
    if (setup.backend == "sim") {
        // The daemon's simulated bench ran this scenario: its conditions and sensors apply.
        try {
            const config::Scenario sc = config::load_scenario(cfg.sim.scenario);
            from_scenario(sc, d);
            d.notes.push_back("the daemon's simulated bench: conditions and accelerometer model from scenario '" +
                              cfg.sim.scenario + "'");
        } catch (const std::exception& e) {
            d.notes.push_back("the daemon's simulated bench scenario '" + cfg.sim.scenario +
                              "' does not load here (" + e.what() + "): mass_amp = d1_amp = 0 assumed");
        }
    } else {
        d.notes.push_back("a bench recording: mass_amp = d1_amp = 0, accelerometer AC coupling 0.5 Hz, no bias");
    }
}

bool finite_tick(const daemon::TickRecord& r) {
    return std::isfinite(r.x_chassis) && std::isfinite(r.x_wheel) && std::isfinite(r.x_road) &&
           std::isfinite(r.acc) && std::isfinite(r.u_out);
}

}  // namespace

IdentifyData load_identify_data(const std::string& path, const LoadOptions& opt) {
    using daemon::RecordingReader;
    IdentifyData d;
    d.file = path;
    RecordingReader rd;
    if (!rd.open(path)) throw IdentifyInputError(rd.error());  // names the file and the cause
    daemon::RecordedSetup setup;
    try {
        setup = daemon::parse_recorded_setup(rd.header_json());
    } catch (const std::exception& e) {
        throw IdentifyInputError(path + ": header: " + e.what());
    }
    d.origin = setup.origin.empty() ? "run" : setup.origin;
    d.backend = setup.backend;
    d.controller = setup.controller;
    d.rate_hz = setup.rate_hz;
    if (!(d.rate_hz > 0.0)) throw IdentifyInputError(path + ": header: rate_hz is not positive");

    std::vector<daemon::TickRecord> ticks;
    const daemon::ReadStatus& st = rd.for_each([&](const daemon::TickRecord& r) { ticks.push_back(r); }, {});
    if (st.tail != daemon::TailState::Clean || !st.gaps.empty())
        d.notes.push_back(std::string("the recording is damaged (tail ") + daemon::to_string(st.tail) + ", " +
                          std::to_string(st.gaps.size()) + " gaps): what reads is used, the valve held across");
    if (ticks.size() < 2) throw IdentifyInputError(path + ": fewer than two ticks");

    const bool from_tick0 = ticks.front().tick == 0;
    try {
        if (d.origin == "sim") from_origin_sim(setup, d);
        else from_origin_run(setup, from_tick0, d);
    } catch (const IdentifyInputError&) {
        throw;
    } catch (const std::exception& e) {
        throw IdentifyInputError(path + ": " + e.what());
    }
    if (opt.plant_rate_hz > 0.0) d.plant_rate_hz = opt.plant_rate_hz;
    if (opt.ac_corner_hz >= 0.0) d.accel.corner_hz = opt.ac_corner_hz;
    if (d.plant_rate_hz < d.rate_hz) d.plant_rate_hz = d.rate_hz;

    // Inputs and measurements; time from the first tick; a tick whose read failed or whose
    // values are not finite is simulated (the valve it wrote held) but not compared.
    const std::int64_t t0 = ticks.front().t_ns;
    const std::int64_t to_ns = opt.t_to > 0.0 ? std::llround(opt.t_to * 1e9) : INT64_MAX;
    std::size_t n = 0;
    for (const auto& r : ticks) {
        if (r.t_ns - t0 > to_ns) break;
        ++n;
    }
    if (n < 2) throw IdentifyInputError(path + ": fewer than two ticks before --to");
    d.t_ns.resize(n);
    d.t.resize(n);
    d.zr.resize(n);
    d.u.resize(n);
    d.x1.resize(n);
    d.x3.resize(n);
    d.acc.resize(n);
    d.use.assign(n, 1);
    double last_u = d.conditions.u0;
    const bool sim_clock = d.backend == "sim";
    const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / d.rate_hz));
    for (std::size_t k = 0; k < n; ++k) {
        const auto& r = ticks[k];
        d.t_ns[k] = r.t_ns - t0;
        if (k > 0 && r.tick > ticks[k - 1].tick + 1) d.missing_ticks += r.tick - ticks[k - 1].tick - 1;
        d.missed_slots += r.missed;
        // The simulated bench advances its plant one period per read whatever the wall
        // clock did (a missed slot delays the read, not the plant): its time is the tick count.
        if (sim_clock) d.t_ns[k] = static_cast<std::int64_t>(r.tick - ticks.front().tick) * period_ns;
        if (k > 0 && d.t_ns[k] <= d.t_ns[k - 1])
            throw IdentifyInputError(path + ": time does not increase at tick " + std::to_string(r.tick) +
                                     (sim_clock ? " (tick numbers out of order)" : " (t_ns)"));
        d.t[k] = static_cast<double>(d.t_ns[k]) * 1e-9;
        const bool good = r.daq_status == 0 && finite_tick(r);
        // A failed read leaves the road unknown: hold the last one (linear interpolation
        // between the good neighbours would be better; failures are rare).
        d.zr[k] = good || k == 0 ? (std::isfinite(r.x_road) ? r.x_road : 0.0) : d.zr[k - 1];
        d.u[k] = std::isfinite(r.u_out) ? r.u_out : last_u;
        last_u = d.u[k];
        d.x1[k] = r.x_chassis;
        d.x3[k] = r.x_wheel;
        d.acc[k] = r.acc;
        if (!good) d.use[k] = 0;
    }
    if (d.missed_slots > 0)
        d.notes.push_back(std::to_string(d.missed_slots) +
                          (sim_clock ? " missed slots: the simulated bench's plant does not advance for them (one period per read)"
                                     : " missed slots: integrated over the real time, valve held"));
    if (d.missing_ticks > 0)
        d.notes.push_back(std::to_string(d.missing_ticks) +
                          " tick records missing: their valve voltage is unknown, the last one is held");

    // Initial state: at rest when the recording starts with the loop (the plant starts at
    // equilibrium, as the simulated bench does and a bench at rest is); otherwise measured.
    d.init_rest = from_tick0;
    if (opt.init == "rest") d.init_rest = true;
    else if (opt.init == "measured") d.init_rest = false;
    else if (!opt.init.empty()) throw IdentifyInputError("--init must be rest or measured, not '" + opt.init + "'");
    if (!d.init_rest) {
        // Velocities by the second-order forward difference over ~5 ms (several encoder counts).
        const std::size_t mmax = std::max<std::size_t>(1, (n - 1) / 2);
        const std::size_t m = std::clamp<std::size_t>(static_cast<std::size_t>(std::max(1L, std::lround(0.005 * d.rate_hz))), 1, mmax);
        const double h = d.t[m] - d.t[0];
        auto slope = [&](const std::vector<double>& x) {
            return m >= 1 && 2 * m < n ? (-3.0 * x[0] + 4.0 * x[m] - x[2 * m]) / (2.0 * h) : 0.0;
        };
        d.init.x1 = d.x1[0];
        d.init.x2 = slope(d.x1);
        d.init.x3 = d.x3[0];
        d.init.x4 = slope(d.x3);
        d.init.uv = d.u[0];
        double s = 0.0;
        const std::size_t na = std::min<std::size_t>(5, n);
        for (std::size_t k = 0; k < na; ++k) s += d.acc[k];
        d.acc0 = s / static_cast<double>(na);
        d.notes.push_back(std::string(from_tick0 ? "--init measured" : "the recording does not start with the loop") +
                          ": initial state from the first samples (velocities by differences), a settling window excluded");
    }
    d.settle_s = opt.settle_s >= 0.0 ? opt.settle_s : (d.init_rest ? 0.0 : 0.2);

    // The daemon's zeroing: the window's ticks are raw, those after are minus the window's
    // mean. The road input is the same throughout: the window's ticks zeroed the same way;
    // on the simulated bench (whose readings are deviations already) the mean is added back
    // to all, since the daemon's zeroing there subtracted motion, not an offset; on a bench
    // zeroed at rest the zeroed road is the deviation from equilibrium.
    if (d.zero_window > 0 && d.zero_window < n) {
        double mw = 0.0;
        for (std::size_t k = 0; k < d.zero_window; ++k) mw += d.zr[k];
        mw /= static_cast<double>(d.zero_window);
        for (std::size_t k = 0; k < d.zero_window; ++k) d.zr[k] -= mw;
        if (d.backend == "sim")
            for (double& z : d.zr) z += mw;
    }

    // Ticks that count: after the zeroing window and the settling window, from --from.
    const double from = std::max(d.settle_s, opt.t_from);
    for (std::size_t k = 0; k < n; ++k)
        if (k < d.zero_window || d.t[k] < from) d.use[k] = 0;
    if (d.zero_window > 0)
        d.notes.push_back("the first " + std::to_string(d.zero_window) +
                          " ticks are the daemon's zeroing window: excluded, the simulated outputs zeroed over them");
    return d;
}

}  // namespace suspd::tuning
