// Rebuilding the run a recording came from: its config (or scenario) from the header, the
// gains in force at its first tick, then the user's replacements.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "suspd/config/sim_bench.hpp"
#include "suspd/offline/replay.hpp"
#include "suspd/recording/header_json.hpp"

namespace suspd::daemon {

namespace {

// The header's text in a private temporary file, for the loaders (which read files);
// removed on scope exit. Messages naming it are reworded to name the recording.
class TempText {
public:
    TempText(const std::string& text, const char* suffix) {
        std::string tmpl = (std::filesystem::temp_directory_path() / "suspd-replay-XXXXXX").string() + suffix;
        const int fd = ::mkstemps(tmpl.data(), static_cast<int>(std::char_traits<char>::length(suffix)));
        if (fd < 0) throw std::runtime_error("cannot create a temporary file for the recorded config");
        path_ = tmpl;
        std::size_t off = 0;
        while (off < text.size()) {
            const ssize_t n = ::write(fd, text.data() + off, text.size() - off);
            if (n <= 0) {
                ::close(fd);
                ::unlink(path_.c_str());  // no destructor runs for a throwing constructor
                throw std::runtime_error("cannot write the recorded config to a temporary file");
            }
            off += static_cast<std::size_t>(n);
        }
        ::close(fd);
    }
    ~TempText() {
        std::error_code ec;
        std::filesystem::remove(path_, ec);
    }
    TempText(const TempText&) = delete;
    TempText& operator=(const TempText&) = delete;
    const std::string& path() const { return path_; }
    std::string reword(const std::string& msg, const std::string& as) const {
        std::string out = msg;
        for (std::size_t at = out.find(path_); at != std::string::npos; at = out.find(path_, at + as.size()))
            out.replace(at, path_.size(), as);
        return out;
    }

private:
    std::string path_;
};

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

// The recorded text names the gains file it loaded on the bench PC; the header's gains
// are those values, so the file is not needed (and may not exist here).
std::string without_gains_file(const std::string& text) {
    std::istringstream in(text);
    std::string line, out;
    while (std::getline(in, line))
        if (line.rfind("gains_file:", 0) != 0) out += line + "\n";
    return out;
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
        TempText tmp(sc["text"].get<std::string>(), ".yaml");
        config::Scenario scenario;
        try {
            scenario = config::load_scenario(tmp.path(), so);
        } catch (const config::ConfigError& e) {
            throw config::ConfigError(tmp.reword(e.what(), "(the recording's scenario)"));
        }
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
        TempText tmp(without_gains_file(setup.config_text), ".yaml");
        try {
            cfg = config::load_daemon_config(tmp.path(), sets);
        } catch (const config::ConfigError& e) {
            // A sim-backend config names a scenario this machine may not have; replay does
            // not need it (the inputs are recorded), so judge the rest without it.
            std::vector<config::Override> card = sets;
            card.insert(card.begin(), {"daq.backend", "comedi"});
            try {
                cfg = config::load_daemon_config(tmp.path(), card);
                p.notes.push_back("the recorded config's simulated bench does not load here (" +
                                  tmp.reword(e.what(), "(the recording's config)") + "); replayed without it");
            } catch (const config::ConfigError&) {
                throw config::ConfigError(tmp.reword(e.what(), "(the recording's config)"));
            }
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
