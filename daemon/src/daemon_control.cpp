#include "suspd/daemon/daemon_control.hpp"

#include <cstdio>
#include <sstream>
#include <thread>

#include "suspd/config/error.hpp"
#include "suspd/config/scenario.hpp"

namespace suspd::daemon {

nlohmann::json gains_json(const control::Gains& g) {
    return {{"lambda", g.lambda},
            {"eta", g.eta},
            {"v1", g.v1},
            {"v2", g.v2},
            {"switching", g.switching == control::SwitchingKind::Sign ? "sign" : "sat"},
            {"phi", g.phi},
            {"d1dot_tau", g.d1dot_tau},
            {"adaptive",
             {{"enabled", g.adaptive.enabled},
              {"kappa", g.adaptive.kappa},
              {"leakage", g.adaptive.leakage},
              {"eta_min", g.adaptive.eta_min},
              {"eta_max", g.adaptive.eta_max}}}};
}

nlohmann::json snapshot_json(const LoopSnapshot& s, double rate_hz) {
    nlohmann::json j;
    j["state"] = to_string(s.state);
    j["tick"] = s.tick;
    j["rate_hz"] = rate_hz;
    j["zeroed"] = s.zeroed;
    j["controller"] = control::to_string(s.controller);
    j["gains"] = gains_json(s.gains);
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

DaemonControl::DaemonControl(RtLoop& loop, Recorder& recorder, const config::DaemonConfig& cfg,
                             std::string header_json)
    : loop_(loop), rec_(recorder), cfg_(cfg), header_(std::move(header_json)) {}

LoopSnapshot DaemonControl::refresh() {
    std::lock_guard<std::mutex> g(snapshot_mutex_);
    LoopSnapshot s;
    while (loop_.poll_snapshot(s)) last_ = s;
    return last_;
}

Reply DaemonControl::status() {
    const LoopSnapshot s = refresh();
    Reply r;
    r.data = snapshot_json(s, cfg_.loop.rate_hz);
    r.data["recording"] = rec_.recording() ? nlohmann::json(rec_.path()) : nlohmann::json(nullptr);
    r.data["drops"] = rec_.drops();
    return r;
}

std::string DaemonControl::status_line() {
    const LoopSnapshot s = refresh();
    std::ostringstream o;
    o << to_string(s.state) << " " << control::to_string(s.controller) << " tick " << s.tick << " p99 "
      << s.latency.p99_us << " us, overruns " << s.overruns << ", drops " << s.drops;
    if (s.fault != FaultCause::None) o << ", fault " << to_string(s.fault);
    return o.str();
}

void DaemonControl::event(std::uint64_t tick, EventKind kind, const std::string& text) {
    // The event queue has one producer: the socket thread and SIGHUP take turns here.
    std::lock_guard<std::mutex> g(event_mutex_);
    if (rec_.recording()) rec_.push_event(make_event(tick, kind, text));
}

Reply DaemonControl::send(LoopCommand c, const char* what) {
    std::lock_guard<std::mutex> g(request_mutex_);
    c.id = next_id_++;
    if (!loop_.running()) return {false, "the loop is not running", nullptr};
    if (!loop_.post(c)) return {false, "the loop's command queue is full", nullptr};
    // The loop answers at its next tick boundary; a second is hundreds of ticks.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    LoopReply rep;
    while (std::chrono::steady_clock::now() < deadline) {
        while (loop_.poll_reply(rep)) {
            if (rep.id != c.id) continue;  // an answer to a request that timed out earlier
            Reply r;
            r.ok = rep.ok;
            r.data = {{"tick", rep.tick}};
            if (!rep.ok) r.error = std::string(what) + ": " + rep.error;
            if (rep.ok) event(rep.tick, EventKind::StateChange, what);
            return r;
        }
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    return {false, std::string(what) + ": the loop did not answer within 1 s", nullptr};
}

Reply DaemonControl::arm() {
    LoopCommand c;
    c.kind = LoopCommand::Kind::Arm;
    return send(c, "arm");
}
Reply DaemonControl::disarm() {
    LoopCommand c;
    c.kind = LoopCommand::Kind::Disarm;
    return send(c, "disarm");
}
Reply DaemonControl::reset() {
    LoopCommand c;
    c.kind = LoopCommand::Kind::Reset;
    return send(c, "reset");
}

Reply DaemonControl::controller(const std::string& name) {
    LoopCommand c;
    c.kind = LoopCommand::Kind::SelectController;
    if (!control::parse_controller_kind(name.c_str(), c.controller))
        return {false, "controller '" + name + "' is unknown; allowed: passive, smc, smc-ndob", nullptr};
    return send(c, ("controller " + name).c_str());
}

Reply DaemonControl::apply_gains(const control::Gains& g, const std::string& source) {
    LoopCommand c;
    c.kind = LoopCommand::Kind::SetGains;
    c.gains = g;
    Reply r = send(c, "gains");
    if (r.ok) {
        // Events hold 120 characters: the gains in force, compactly, then what asked for them.
        char buf[160];
        std::snprintf(buf, sizeof buf, "lambda=%g eta=%g v1=%g v2=%g %s phi=%g%s <- ", g.lambda, g.eta, g.v1, g.v2,
                      g.switching == control::SwitchingKind::Sign ? "sign" : "sat", g.phi,
                      g.adaptive.enabled ? " adaptive" : "");
        const std::string text = buf + source;
        event(r.data["tick"].get<std::uint64_t>(), EventKind::GainChange, text);
        r.data["gains"] = gains_json(g);
    }
    return r;
}

Reply DaemonControl::gains_set(const std::map<std::string, std::string>& kv) {
    std::vector<config::Override> sets;
    std::string text;
    for (const auto& [k, v] : kv) {
        sets.push_back({k, v});
        text += (text.empty() ? "" : " ") + k + "=" + v;
    }
    control::Gains g;
    try {
        g = config::apply_gain_overrides(refresh().gains, sets);
    } catch (const config::ConfigError& e) {
        return {false, std::string("gains rejected, old gains kept: ") + e.what(), nullptr};
    }
    return apply_gains(g, "gains set " + text);
}

Reply DaemonControl::gains_load(const std::string& file) {
    control::Gains g;
    try {
        g = config::load_gains_file(file);
    } catch (const config::ConfigError& e) {
        return {false, std::string("gains rejected, old gains kept: ") + e.what(), nullptr};
    }
    return apply_gains(g, "gains load " + file);
}

Reply DaemonControl::reload_gains() {
    control::Gains g;
    try {
        g = config::reload_gains(cfg_);
    } catch (const config::ConfigError& e) {
        return {false, std::string("SIGHUP: gains rejected, old gains kept: ") + e.what(), nullptr};
    }
    return apply_gains(g, "SIGHUP reload " + (cfg_.gains_file.empty() ? cfg_.file : cfg_.gains_file));
}

Reply DaemonControl::record_start(const std::string& file) {
    if (rec_.recording()) return {false, "already recording to " + rec_.path() + ": record stop first", nullptr};
    std::string path = file;
    if (!path.empty() && path[0] != '/') path = cfg_.recording.dir + "/" + path;
    if (!rec_.start(path, header_)) return {false, "cannot record to " + path + ": " + rec_.last_error(), nullptr};
    return {true, "", {{"file", path}, {"tick", loop_.ticks()}}};
}

Reply DaemonControl::record_stop() {
    if (!rec_.recording()) return {false, "not recording", nullptr};
    const RecordingSummary s = rec_.stop();
    Reply r;
    r.ok = s.ok;
    r.error = s.error;
    r.data = {{"file", s.path}, {"ticks", s.ticks}, {"events", s.events}, {"drops", s.tick_drops}};
    return r;
}

}  // namespace suspd::daemon
