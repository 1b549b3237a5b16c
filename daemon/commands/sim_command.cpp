// `suspd sim`: the paper's comparison as a command (issue: the control law and the simulated bench).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "suspd/config/error.hpp"
#include "suspd/config/scenario.hpp"
#include "suspd/control/gain_table.hpp"
#include "commands.hpp"
#include "suspd/offline/sim_run.hpp"
#include "suspd/drivers/daq.hpp"

namespace suspd::daemon {

void add_sim_command(CLI::App& app, SimArgs& a) {
    CLI::App* s = app.add_subcommand("sim", "Run a scenario offline on the simulated bench, as fast as possible");
    s->add_option("--scenario", a.scenario, "Scenario name (config/scenarios/NAME.yaml) or file")
        ->capture_default_str();
    s->add_option("--controller", a.controllers, "Comma-separated subset of passive,smc,smc-ndob");
    s->add_option("--rate", a.rate_hz, "Control rate in Hz (default: the scenario's)");
    s->add_option("--road-csv", a.road_csv, "Replace the road by a file of t,zr rows");
    s->add_option("--gains", a.gains, "Gain file (the same YAML the daemon loads)");
    s->add_option("--plant", a.plant,
                  "Plant file (keys of the scenario's plant: section, e.g. from suspd identify) over the scenario's plant");
    s->add_option("--set", a.sets, "Override one value: KEY=VALUE (dotted path, e.g. gains.lambda=12)");
    s->add_flag("--json", a.json, "Print one JSON object instead of the table");
    s->add_option("--trace", a.trace_dir, "Write one CSV trace per controller into DIR");
    s->add_option("--record", a.record,
                  "Write the run as a recording (the daemon's format; one controller: --controller NAME)");
    s->add_option("--road-from", a.road_from,
                  "Take the road plate's measured position of a recording as the road (the run lasts as long)");
}

namespace {

struct Row {
    const char* name;
    double control::Metrics::*field;
    const char* fmt;
};
constexpr Row kRows[] = {
    {"peak_acc [m/s^2]", &control::Metrics::peak_acc, "%12.4f"},
    {"rms_acc [m/s^2]", &control::Metrics::rms_acc, "%12.4f"},
    {"rms_acc_w [m/s^2]", &control::Metrics::rms_acc_w, "%12.4f"},
    {"peak_x1 [m]", &control::Metrics::peak_x1, "%12.5f"},
    {"peak_rsd [-]", &control::Metrics::peak_rsd, "%12.4f"},
    {"peak_rtf [-]", &control::Metrics::peak_rtf, "%12.4f"},
    {"sat_frac [-]", &control::Metrics::sat_frac, "%12.4f"},
    {"liftoff_frac [-]", &control::Metrics::liftoff_frac, "%12.4f"},
    // ISO 2631-1's figures for shocks, weighted like rms_acc_w.
    {"crest_factor [-]", &control::Metrics::crest_factor, "%12.3f"},
    {"mtvv [m/s^2]", &control::Metrics::mtvv, "%12.4f"},
    {"vdv [m/s^1.75]", &control::Metrics::vdv, "%12.4f"},
};
constexpr const char* kJsonKeys[] = {"peak_acc", "rms_acc",  "rms_acc_w",    "peak_x1",      "peak_rsd", "peak_rtf",
                                     "sat_frac", "liftoff_frac", "crest_factor", "mtvv", "vdv"};
static_assert(std::size(kJsonKeys) == std::size(kRows));

void print_table(const config::Scenario& sc, const std::vector<SimRunResult>& rs, double wall) {
    std::printf("scenario %s: %.1f s, control %.0f Hz, plant %.0f Hz, sensors %s, switching %s, weighting %s\n\n",
                sc.name.c_str(), sc.duration, sc.control_rate_hz, sc.plant_rate_hz, sc.sensor_level.c_str(),
                control::switching_name(sc.gains.switching), control::to_string(sc.metrics_weighting));
    std::printf("%-20s", "measure");
    const SimRunResult* passive = nullptr;
    const SimRunResult* ndob = nullptr;
    for (const auto& r : rs) {
        std::printf("%12s", control::to_string(r.kind));
        if (r.kind == control::ControllerKind::Passive) passive = &r;
        if (r.kind == control::ControllerKind::SmcNdob) ndob = &r;
    }
    const bool pct = passive != nullptr && ndob != nullptr;
    if (pct) std::printf("%22s", "smc-ndob vs passive");
    std::printf("\n");
    for (const Row& row : kRows) {
        std::printf("%-20s", row.name);
        for (const auto& r : rs) std::printf(row.fmt, r.metrics.*row.field);
        if (pct) {
            const double p = passive->metrics.*row.field, q = ndob->metrics.*row.field;
            if (p != 0.0)
                std::printf("%21.1f%%", 100.0 * (q - p) / p);
            else
                std::printf("%22s", "-");
        }
        std::printf("\n");
    }
    for (const auto& r : rs) {
        if (r.plant_failed)
            std::printf("\n%s: the plant went non-finite at t = %.4f s (state %s); the run stopped there\n",
                        control::to_string(r.kind), r.fail_time, r.fail_state.c_str());
    }
    std::printf("\nwall %.3f s for %zu run(s)\n", wall, rs.size());
}

}  // namespace

int run_sim_command(const SimArgs& a) {
    config::Scenario sc;
    SimRunExtras extras;
    RecordingWriter writer;
    std::vector<config::Override> sets;  // as given, for a recording's header
    try {
        config::ScenarioOptions opt;
        opt.gains_file = a.gains;
        opt.plant_file = a.plant;
        for (const auto& s : a.sets) opt.sets.push_back(config::parse_override(s));
        if (a.rate_hz != 0.0) opt.sets.push_back({"control.rate", std::to_string(a.rate_hz)});
        if (!a.controllers.empty()) opt.sets.push_back({"control.controllers", a.controllers});
        opt.road_csv = a.road_csv;
        sc = config::load_scenario(a.scenario, opt);
        sets = opt.sets;
        config::make_road(sc.road);  // a malformed CSV fails here, before any run
        if (!a.road_from.empty() && !a.road_csv.empty())
            throw config::ConfigError("--road-from and --road-csv both replace the road: give one");
        if (!a.record.empty() && sc.controllers.size() != 1)
            throw config::ConfigError("--record writes one controller's run: add --controller NAME (passive, smc or smc-ndob)");
        if (!a.road_from.empty()) {
            try {
                extras.road = road_from_recording(a.road_from, &sc.duration);
            } catch (const std::runtime_error& e) {
                throw config::ConfigError("--road-from " + a.road_from + ": " + e.what());
            }
        }
        if (!a.record.empty()) {
            if (!writer.open(a.record, sim_recording_header(sc, sc.controllers[0], sets),
                             RecordingWriter::OpenMode::Truncate))
                throw config::ConfigError("--record: " + writer.error());
            extras.record = &writer;
        }
    } catch (const config::ConfigError& e) {
        std::fprintf(stderr, "suspd sim: %s\n", e.what());
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "suspd sim: %s\n", e.what());
        return kExitBadInput;
    }

    const auto t0 = std::chrono::steady_clock::now();
    std::vector<SimRunResult> rs;
    try {
        rs = run_all(sc, a.trace_dir, extras);
        if (writer.is_open() && !writer.close()) throw std::runtime_error("--record: " + writer.error());
    } catch (const drivers::DaqError& e) {
        std::fprintf(stderr, "suspd sim: %s\n", e.what());
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "suspd sim: %s\n", e.what());
        return kExitRunFailed;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    if (a.json) {
        nlohmann::ordered_json j;
        j["scenario"] = sc.name;
        j["rate_hz"] = sc.control_rate_hz;
        j["sim_seconds"] = sc.duration;
        j["wall_seconds"] = wall;
        j["weighting"] = control::to_string(sc.metrics_weighting);  // of rms_acc_w, crest_factor, mtvv, vdv
        nlohmann::ordered_json cs = nlohmann::ordered_json::object();
        for (const auto& r : rs) {
            nlohmann::ordered_json m;
            for (std::size_t i = 0; i < std::size(kRows); ++i) m[kJsonKeys[i]] = r.metrics.*kRows[i].field;
            if (r.plant_failed) m["failed"] = {{"t", r.fail_time}, {"state", r.fail_state}};
            cs[control::to_string(r.kind)] = m;
        }
        j["controllers"] = cs;
        std::cout << j.dump() << "\n";
    } else {
        print_table(sc, rs, wall);
    }
    for (const auto& r : rs) {
        if (r.plant_failed) {
            std::fprintf(stderr, "suspd sim: %s: the plant went non-finite at t = %.4f s (state %s)\n",
                         control::to_string(r.kind), r.fail_time, r.fail_state.c_str());
            return kExitRunFailed;
        }
    }
    return kExitOk;
}

}  // namespace suspd::daemon
