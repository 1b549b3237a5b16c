// Rebuilding the run a recording came from: its config (or scenario) from the header, the
// gains in force at its first tick, then the user's replacements.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "suspd/config/sim_bench.hpp"
#include "suspd/offline/recorded_config.hpp"
#include "suspd/offline/replay.hpp"
#include "suspd/recording/header_json.hpp"

namespace suspd::daemon {

namespace {

// {"lambda": 15, "adaptive": {"enabled": true}} -> gains.lambda=15, gains.adaptive.enabled=true
void flatten(const nlohmann::json& j, const std::string& prefix, std::vector<config::Override>& out) {
    for (const auto& [k, v] : j.items()) {
        const std::string key = prefix + "." + k;
        if (v.is_object())
            flatten(v, key, out);
        else if (v.is_string())
            out.push_back({key, v.get<std::string>()});
        else if (v.is_boolean() || v.is_number())
            out.push_back({key, v.dump()});  // numbers in shortest round-trip form: exact
    }
}

std::vector<config::Override> gain_sets(const std::vector<config::Override>& sets) {
    std::vector<config::Override> g;
    for (const auto& s : sets)
        if (s.key.rfind("gains.", 0) == 0) g.push_back({s.key.substr(6), s.value});
    return g;
}

}  // namespace

ReplayPlan plan_replay(const RecordedSetup& setup, const ReplayOptions& opt) {
    ReplayPlan p;
    const bool user_gain_sets = !gain_sets(opt.sets).empty();
    p.gains_overridden = !opt.gains_file.empty() || user_gain_sets || !opt.config_file.empty();
    control::ControllerKind kind = control::ControllerKind::SmcNdob;
    if (!setup.controller.empty() && !control::parse_controller_kind(setup.controller.c_str(), kind))
        throw std::runtime_error("header: controller '" + setup.controller + "' is unknown");
    if (!opt.controller.empty()) {
        if (!control::parse_controller_kind(opt.controller.c_str(), p.forced))
            throw config::ConfigError("--controller '" + opt.controller + "' is unknown; allowed: passive, smc, smc-ndob");
        p.controller_forced = true;
        kind = p.forced;
    }

    if (setup.origin == "sim") {
        // A `suspd sim --record` run: its scenario as it was loaded, with the same overrides.
        const nlohmann::json& sc = setup.scenario;
        if (!sc.contains("text") || !sc["text"].is_string())
            throw std::runtime_error("header: scenario.text is missing; cannot rebuild the simulated run");
        config::ScenarioOptions so;
        // The recorded overrides; the gains among them only when no --gains replaces them
        // (a scenario's sets apply after its gains file).
        if (sc.contains("sets") && sc["sets"].is_array())
            for (const auto& s : sc["sets"])
                if (s.is_string()) {
                    config::Override o = config::parse_override(s.get<std::string>());
                    if (opt.gains_file.empty() || o.key.rfind("gains.", 0) != 0) so.sets.push_back(std::move(o));
                }
        if (opt.gains_file.empty() && setup.gains.is_object()) flatten(setup.gains, "gains", so.sets);
        if (!opt.config_file.empty())
            throw config::ConfigError("--config: this recording comes from `suspd sim` (a scenario), not a daemon config; "
                                      "use --set or --gains");
        for (const auto& s : opt.sets) so.sets.push_back(s);
        so.gains_file = opt.gains_file;
        const config::Scenario scenario = load_recorded_scenario(sc["text"].get<std::string>(), so);
        p.map = config::sim_channel_map(scenario);
        p.spec = pipeline_spec(scenario, kind);
        p.spec.rate_hz = setup.rate_hz;
        p.gains = gains_json(scenario.gains);
        return p;
    }

    config::DaemonConfig cfg;
    if (!opt.config_file.empty()) {
        cfg = config::load_daemon_config(opt.config_file, opt.sets);
        p.notes.push_back("--config " + opt.config_file + " replaces the recorded config");
    } else {
        if (setup.config_text.empty())
            throw std::runtime_error("header: no config (the recording predates self-contained headers); give --config");
        std::vector<config::Override> sets;
        if (setup.gains.is_object()) flatten(setup.gains, "gains", sets);
        sets.insert(sets.end(), opt.sets.begin(), opt.sets.end());
        try {
            cfg = load_recorded_config(setup.config_text, sets);
        } catch (const config::ConfigError& e) {
            // A sim-backend config names a scenario this machine may not have; replay does
            // not need it (the inputs are recorded), so judge the rest without it.
            std::vector<config::Override> card = sets;
            card.insert(card.begin(), {"daq.backend", "comedi"});
            try {
                cfg = load_recorded_config(setup.config_text, card);
            } catch (const config::ConfigError&) {
                throw e;
            }
            p.notes.push_back(std::string("the recorded config's simulated bench does not load here (") + e.what() +
                              "); replayed without it");
        }
    }
    if (!opt.gains_file.empty()) cfg.gains = config::load_gains_file(opt.gains_file, gain_sets(opt.sets));
    if (cfg.loop.rate_hz != setup.rate_hz) {
        p.notes.push_back("the config's loop.rate differs from the recorded rate; the recorded rate is used");
        cfg.loop.rate_hz = setup.rate_hz;
    }
    p.map = cfg.channels;
    p.spec = pipeline_spec(cfg);
    p.spec.controller = kind;
    p.gains = gains_json(cfg.gains);
    p.config_text = cfg.text;
    return p;
}

}  // namespace suspd::daemon
