#include "suspd/service/loop_commands.hpp"

#include <chrono>
#include <sstream>
#include <thread>

#include "suspd/config/error.hpp"
#include "suspd/config/gains_text.hpp"
#include "suspd/service/recording_path.hpp"
#include "suspd/service/status_json.hpp"

namespace suspd::daemon {

namespace {
LoopCommand command(LoopCommand::Kind k) {
    LoopCommand c;
    c.kind = k;
    return c;
}
}  // namespace

LoopCommands::LoopCommands(RtLoop& loop, Recorder& recorder, const config::DaemonConfig& cfg,
                           std::string header_json)
    : loop_(loop), rec_(recorder), cfg_(cfg), header_(std::move(header_json)), gains_(cfg.gains) {}

LoopSnapshot LoopCommands::refresh() {
    std::lock_guard<std::mutex> g(snapshot_mutex_);
    LoopSnapshot s;
    while (loop_.poll_snapshot(s)) last_ = s;
    return last_;
}

LoopSnapshot LoopCommands::refresh_with_figures() {
    LoopSnapshot s = refresh();
    // Percentiles are computed here, off the loop, from its atomic histogram counters
    // (O(bins): only for status, not on every refresh).
    s.latency = loop_.latency().figures();
    s.compute = loop_.compute().figures();
    return s;
}

control::Gains LoopCommands::gains() const {
    std::lock_guard<std::mutex> g(gains_mutex_);
    return gains_;
}

Reply LoopCommands::status() {
    const LoopSnapshot s = refresh_with_figures();
    Reply r;
    r.data = snapshot_json(s, cfg_.loop.rate_hz);
    r.data["gains"] = gains_json(gains());
    r.data["recording"] = rec_.recording() ? nlohmann::json(rec_.path()) : nlohmann::json(nullptr);
    r.data["drops"] = rec_.drops();
    r.data["recording_health"] = recorder_health_json(rec_.health());
    r.data["experiment"] = experiment_status(r.data["experiment"]);
    return r;
}

std::string LoopCommands::status_line() {
    const LoopSnapshot s = refresh_with_figures();
    std::ostringstream o;
    o << to_string(s.state) << " " << control::to_string(s.controller) << " tick " << s.tick << " p99 "
      << s.latency.p99_us << " us, overruns " << s.overruns << ", drops " << s.drops;
    if (s.fault != FaultCause::None) o << ", fault " << to_string(s.fault);
    if (s.experiment.active)
        o << ", experiment segment " << s.experiment.segment << "/" << s.experiment.segments << " "
          << to_string(s.experiment.phase) << " " << static_cast<int>(100.0 * s.experiment.fraction) << "%";
    return o.str();
}

void LoopCommands::event(std::uint64_t tick, EventKind kind, const std::string& text) {
    // The event queue has one producer: the socket thread and SIGHUP take turns here.
    std::lock_guard<std::mutex> g(event_mutex_);
    if (rec_.recording()) rec_.push_event(make_event(tick, kind, text));
}

// Called with request_mutex_ held.
Reply LoopCommands::send(LoopCommand c, const std::string& what) {
    c.id = next_id_++;
    if (!loop_.running()) return {false, "the loop is not running", nullptr};
    if (!loop_.post(c)) return {false, "the loop's command queue is full", nullptr};
    // The loop answers at its next tick boundary; a second is hundreds of ticks.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    LoopReply rep;
    bool taken = false;
    for (;;) {
        while (loop_.poll_reply(rep)) {
            if (rep.id != c.id) continue;  // an answer to a request that timed out earlier
            Reply r;
            r.ok = rep.ok;
            r.data = {{"tick", rep.tick}};
            if (!rep.ok) r.error = what + ": " + rep.error;
            return r;
        }
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        const auto now = std::chrono::steady_clock::now();
        if (now < deadline) continue;
        // Not answered in time: withdraw it, so it never takes effect later (an `arm` must
        // not land when a stalled loop resumes). If the loop took it first, its reply is at
        // most a tick away.
        if (!taken) {
            if (loop_.withdraw(c.id))
                return {false, what + ": the loop did not answer within 1 s; the request was withdrawn", nullptr};
            taken = true;
        }
        if (now >= deadline + std::chrono::seconds(1))
            return {false, what + ": the loop took the request but did not answer within 2 s", nullptr};
    }
}

Reply LoopCommands::state_change(LoopCommand c, const std::string& what, const Origin& from) {
    std::lock_guard<std::mutex> g(request_mutex_);
    Reply r = send(c, what);
    if (r.ok) event(r.data["tick"].get<std::uint64_t>(), EventKind::StateChange, what + " by " + from.who);
    return r;
}

Reply LoopCommands::arm(const Origin& from) { return state_change(command(LoopCommand::Kind::Arm), "arm", from); }
Reply LoopCommands::disarm(const Origin& from) {
    return state_change(command(LoopCommand::Kind::Disarm), "disarm", from);
}
Reply LoopCommands::reset(const Origin& from) { return state_change(command(LoopCommand::Kind::Reset), "reset", from); }

Reply LoopCommands::controller(const std::string& name, const Origin& from) {
    LoopCommand c = command(LoopCommand::Kind::SelectController);
    if (!control::parse_controller_kind(name.c_str(), c.controller))
        return {false, "controller '" + name + "' is unknown; allowed: passive, smc, smc-ndob", nullptr};
    return state_change(c, "controller " + name, from);
}

// Called with request_mutex_ held.
Reply LoopCommands::apply_gains(const control::Gains& g, const std::string& source, const Origin& from) {
    LoopCommand c = command(LoopCommand::Kind::SetGains);
    c.gains = g;
    Reply r = send(c, "gains");
    if (r.ok) {
        // Events hold 120 characters: what changed, then what asked for it.
        event(r.data["tick"].get<std::uint64_t>(), EventKind::GainChange,
              config::gains_change_text(gains_, g) + " <- " + from.who + ": " + source);
        std::lock_guard<std::mutex> lock(gains_mutex_);
        gains_ = g;
        r.data["gains"] = gains_json(g);
    }
    return r;
}

Reply LoopCommands::gains_set(const std::map<std::string, std::string>& kv, const Origin& from) {
    std::vector<config::Override> sets;
    std::string text;
    for (const auto& [k, v] : kv) {
        sets.push_back({k, v});
        if (!text.empty()) text += ' ';
        text += k + "=" + v;
    }
    // Merged into the gains in force under the request lock: two changes in a row both hold.
    std::lock_guard<std::mutex> lock(request_mutex_);
    control::Gains g;
    try {
        g = config::apply_gain_overrides(gains_, sets);
    } catch (const config::ConfigError& e) {
        return {false, std::string("gains rejected, old gains kept: ") + e.what(), nullptr};
    }
    return apply_gains(g, "gains set " + text, from);
}

Reply LoopCommands::gains_load(const std::string& file, const Origin& from) {
    control::Gains g;
    try {
        g = config::load_gains_file(file);
    } catch (const config::ConfigError& e) {
        return {false, std::string("gains rejected, old gains kept: ") + e.what(), nullptr};
    }
    std::lock_guard<std::mutex> lock(request_mutex_);
    return apply_gains(g, "gains load " + file, from);
}

Reply LoopCommands::reload_gains(const Origin& from) {
    control::Gains g;
    try {
        g = config::reload_gains(cfg_);
    } catch (const config::ConfigError& e) {
        return {false, std::string("SIGHUP: gains rejected, old gains kept: ") + e.what(), nullptr};
    }
    std::lock_guard<std::mutex> lock(request_mutex_);
    return apply_gains(g, "reload " + (cfg_.gains_file.empty() ? cfg_.file : cfg_.gains_file), from);
}

Reply LoopCommands::record_start(const std::string& file, const Origin& /*from*/) {
    std::lock_guard<std::mutex> lock(record_mutex_);
    if (rec_.recording()) return {false, "already recording to " + rec_.path() + ": record stop first", nullptr};
    const RecordingPath where = recording_path(cfg_.recording.dir, file);
    if (!where.ok()) return {false, where.error, nullptr};
    const std::string& path = where.path;
    if (!rec_.start(path, header_now())) return {false, "cannot record to " + path + ": " + rec_.last_error(), nullptr};
    return {true, "", {{"file", path}, {"tick", loop_.ticks()}}};
}

// The daemon's header with what a recording started now needs: its own start time, the
// gains in force (changed since start-up, perhaps) and the controller selected.
std::string LoopCommands::header_now() {
    nlohmann::json h = nlohmann::json::parse(header_, nullptr, false);
    if (!h.is_object()) return header_;
    h["start_time"] = iso_utc_now();
    h["gains"] = gains_json(gains());
    const LoopSnapshot s = refresh();
    if (s.tick != 0) h["controller"] = control::to_string(s.controller);  // else none published yet
    return h.dump();
}

Reply LoopCommands::record_stop(const Origin& /*from*/) {
    std::lock_guard<std::mutex> lock(record_mutex_);
    if (!rec_.recording()) return {false, "not recording", nullptr};
    {
        // The experiment's marks and its end go into this recording: its report needs them.
        std::lock_guard<std::mutex> g(experiment_mutex_);
        if (run_.running && rec_.path() == run_.recording)
            return {false, "experiment " + run_.name + " records into " + run_.recording + ": experiment stop first",
                    nullptr};
    }
    const RecordingSummary s = rec_.stop();
    Reply r;
    r.ok = s.ok;
    r.error = s.error;
    r.data = {{"file", s.path},          {"ticks", s.ticks},
              {"events", s.events},      {"drops", s.tick_drops},
              {"write_errors", s.write_errors}, {"lost_ticks", s.lost_ticks}};
    return r;
}

}  // namespace suspd::daemon
