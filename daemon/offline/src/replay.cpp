#include "suspd/offline/replay.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>

#include <sys/stat.h>

#include "suspd/recording/build_info.hpp"
#include "suspd/recording/header_json.hpp"
#include "suspd/recording/record_fields.hpp"

namespace suspd::daemon {

namespace {

constexpr std::size_t kMaxOnsets = 20;

struct GainEvent {
    std::uint64_t tick;
    std::vector<config::Override> kv;
    bool complete;  // the text held every change (not cut at the event's 120 characters)
    std::string text;
};

// "lambda=15 eta=0.5 <- uid 1000 (op): gains set lambda=15" (loop_commands.cpp): the
// changed gains before " <- ", in shortest round-trip form (config/gains_text.cpp).
GainEvent parse_gain_event(const EventRecord& e) {
    GainEvent g{e.tick, {}, false, std::string(event_text(e))};
    const std::size_t arrow = g.text.find(" <- ");
    g.complete = arrow != std::string::npos;
    std::string changes = g.text.substr(0, arrow);
    // Cut short: the last pair may be cut inside its value ("lambda=1" of "lambda=15").
    if (!g.complete) changes = changes.substr(0, changes.rfind(' ') == std::string::npos ? 0 : changes.rfind(' '));
    std::istringstream in(changes);
    std::string word;
    while (in >> word) {
        const std::size_t eq = word.find('=');
        if (eq == std::string::npos || eq == 0) {
            if (word != "unchanged") g.complete = false;
            continue;
        }
        g.kv.push_back({word.substr(0, eq), word.substr(eq + 1)});
    }
    return g;
}

// Events first: a gain change can land in the file after the ticks it applies to.
void read_events(const std::string& path, std::vector<GainEvent>& gains, std::vector<std::uint64_t>& arms,
                 std::vector<EventRecord>& states) {
    RecordingReader rd;
    if (!rd.open(path)) return;
    RecordingBlock b;
    while (rd.next_block(b)) {
        if (b.kind != BlockKind::Events) continue;
        for (const EventRecord& e : b.events) {
            if (e.kind == EventKind::GainChange) gains.push_back(parse_gain_event(e));
            if (e.kind == EventKind::StateChange && event_text(e).rfind("arm ", 0) == 0) arms.push_back(e.tick);
            if (e.kind == EventKind::StateChange) states.push_back(e);
        }
    }
    std::stable_sort(gains.begin(), gains.end(), [](const GainEvent& x, const GainEvent& y) { return x.tick < y.tick; });
    std::sort(arms.begin(), arms.end());
}

// The commands the loop applied before recorded tick `cur` ran, read off the recorded
// states (arm_when_ready leaves no event) and, where a fault in the same tick hides an
// arm, off the state-change events.
void apply_commands(Pipeline& pipe, const ReplayPlan& plan, const TickRecord& prev, const TickRecord& cur,
                    bool arm_event) {
    Tick& t = pipe.tick();
    const bool ctrl_changed = cur.controller != prev.controller;
    const bool armed_now = cur.state == LoopState::Armed;
    const bool armed_before = prev.state == LoopState::Armed;
    // ARMED -> FAULT happens inside a tick (the replay's own supervisor decides); only
    // ARMED -> IDLE, or a controller change, was a disarm.
    if (armed_before && (cur.state == LoopState::Idle || (armed_now && ctrl_changed))) t.disarm();
    if (prev.state == LoopState::Fault && cur.state != LoopState::Fault) t.reset_fault();
    if (ctrl_changed && !plan.controller_forced && cur.controller <= 2)
        pipe.select(static_cast<control::ControllerKind>(cur.controller));
    if ((armed_now && (!armed_before || ctrl_changed)) ||
        (arm_event && cur.state == LoopState::Fault && prev.state != LoopState::Fault))
        t.arm(nullptr);
}

}  // namespace

void ValveFigures::add(const TickRecord& r, const TickRecord* prev) noexcept {
    if (ticks == 0) min_u = max_u = r.u_out;
    ++ticks;
    sum_u += r.u_out;
    sum_u2 += r.u_out * r.u_out;
    min_u = std::min(min_u, r.u_out);
    max_u = std::max(max_u, r.u_out);
    if (r.state == LoopState::Armed) ++armed_ticks;
    if (r.saturated != 0) ++saturated_ticks;
    if (r.state == LoopState::Fault && (prev == nullptr || prev->state != LoopState::Fault)) ++faults;
}

nlohmann::json ValveFigures::json(double rate_hz) const {
    const double n = ticks > 0 ? static_cast<double>(ticks) : 1.0;
    const double mean = sum_u / n;
    return {{"armed_s", static_cast<double>(armed_ticks) / rate_hz},
            {"mean_u", mean},
            {"rms_u", std::sqrt(sum_u2 / n)},
            {"std_u", std::sqrt(std::max(0.0, sum_u2 / n - mean * mean))},
            {"min_u", min_u},
            {"max_u", max_u},
            {"sat_frac", armed_ticks > 0 ? static_cast<double>(saturated_ticks) / static_cast<double>(armed_ticks) : 0.0},
            {"faults", faults}};
}

ReplayResult replay_recording(const std::string& path, const ReplayOptions& opt) {
    const auto wall0 = std::chrono::steady_clock::now();
    ReplayResult res;
    res.path = path;
    RecordingReader rd;
    if (!rd.open(path)) throw std::runtime_error(rd.error());
    const RecordedSetup setup = parse_recorded_setup(rd.header_json());
    const ReplayPlan plan = plan_replay(setup, opt);
    res.rate_hz = setup.rate_hz;
    res.warnings = plan.notes;

    // Identity needs the arithmetic of the build that recorded it.
    const std::string here = build_json().value("git", std::string("unknown"));
    bool same_build = !setup.build.empty() && setup.build == here && here != "unknown" &&
                      setup.suspd_version == build_version();
    if (!same_build)
        res.warnings.push_back("recorded by suspd " + (setup.suspd_version.empty() ? "?" : setup.suspd_version) +
                               " (" + (setup.build.empty() ? "build unknown" : setup.build) + "), replayed by " +
                               build_version() + " (" + here +
                               "): another build may round differently, so bit-identity is not expected");
    else if (here.find("-dirty") != std::string::npos)
        res.warnings.push_back("this build is from a modified checkout (" + here +
                               "): its id does not pin the code, identity is checked all the same");
    if (plan.gains_overridden) res.warnings.push_back("gains replaced: recorded gain changes are not replayed");
    if (plan.controller_forced) res.warnings.push_back("controller replaced by " + opt.controller);

    std::vector<GainEvent> gain_events;
    std::vector<std::uint64_t> arm_ticks;
    std::vector<EventRecord> state_events;
    read_events(path, gain_events, arm_ticks, state_events);

    auto frames = std::make_unique<HandedFrame>();
    HandedFrame* hand = frames.get();
    drivers::ReplayDaq daq(replay_daq_config(setup), std::move(frames));
    daq.open(plan.map);
    Pipeline pipe(daq, plan.map, plan.spec);
    pipe.select(plan.controller_forced ? plan.forced : plan.spec.controller);
    control::Gains gains = pipe.gains();

    RecordingWriter out;
    if (!opt.record.empty()) {
        struct stat a{}, b{};
        if (::stat(opt.record.c_str(), &a) == 0 && ::stat(path.c_str(), &b) == 0 && a.st_dev == b.st_dev &&
            a.st_ino == b.st_ino)
            throw config::ConfigError("--record " + opt.record + " is the recording being replayed");
        nlohmann::json h = nlohmann::json::parse(rd.header_json(), nullptr, false);
        if (!h.is_object()) h = nlohmann::json::object();
        h["backend"] = "replay";
        h["replayed_backend"] = setup.backend;
        h["replay_of"] = path;
        h["start_time"] = iso_utc_now();
        h["suspd_version"] = build_version();
        h["build"] = build_json();
        h["gains"] = plan.gains;
        if (!plan.config_text.empty()) h["config"] = plan.config_text;
        if (plan.controller_forced) h["controller"] = opt.controller;
        h.update(record_layout_json());
        if (!out.open(opt.record, h.dump(), RecordingWriter::OpenMode::Truncate))
            throw config::ConfigError("--record: " + out.error());
    }

    std::size_t next_gain = 0, next_arm = 0;
    TickRecord prev{}, last_out{};
    bool have_prev = false;
    bool prev_differs = false;
    bool mid_run = false;
    double sum_du2 = 0.0;
    RecordingBlock b;
    while (rd.next_block(b)) {
        if (b.kind != BlockKind::Ticks) continue;
        for (const TickRecord& r : b.ticks) {
            if (!have_prev && r.tick != 0) mid_run = true;
            if (!have_prev && r.tick != 0)
                res.warnings.push_back("the recording starts at tick " + std::to_string(r.tick) +
                                       " (record start during a run): the estimator's and controller's state "
                                       "before it is unknown, so identity is not expected");
            if (have_prev && r.tick != prev.tick + 1) ++res.gaps;
            // Gain changes up to this tick (the loop applied them before running it).
            while (next_gain < gain_events.size() && gain_events[next_gain].tick <= r.tick) {
                const GainEvent& g = gain_events[next_gain++];
                if (plan.gains_overridden) {
                    ++res.gain_changes_skipped;
                    continue;
                }
                if (!g.complete)
                    res.warnings.push_back("the gain change at tick " + std::to_string(g.tick) +
                                           " was cut to the event's length; replayed as far as it reads: '" + g.text + "'");
                try {
                    gains = config::apply_gain_overrides(gains, g.kv);
                    pipe.set_gains(gains);
                    ++res.gain_changes_replayed;
                } catch (const config::ConfigError& e) {
                    res.warnings.push_back("the gain change at tick " + std::to_string(g.tick) + " does not apply: " +
                                           e.what());
                }
            }
            bool arm_event = false;
            while (next_arm < arm_ticks.size() && arm_ticks[next_arm] <= r.tick) arm_event = arm_ticks[next_arm++] == r.tick;
            if (have_prev) {
                apply_commands(pipe, plan, prev, r, arm_event);
            } else {
                // The controller in force at the first tick (`--arm` is not in the header's).
                if (!plan.controller_forced && r.controller <= 2)
                    pipe.select(static_cast<control::ControllerKind>(r.controller));
                if (r.state == LoopState::Armed) pipe.tick().arm(nullptr);
            }

            hand->set(replay_frame(r, have_prev ? &prev : nullptr));
            const TickRecord& o = pipe.tick().run(r.tick, r.t_ns, r.overruns, r.missed);
            ++res.ticks;
            const double du = o.u_out - r.u_out;
            if (std::memcmp(&o.u_out, &r.u_out, sizeof(double)) != 0) {
                ++res.differing_ticks;
                if (!res.first_diff_tick) res.first_diff_tick = r.tick;
                res.max_abs_du = std::max(res.max_abs_du, std::fabs(du));
                sum_du2 += du * du;
            }
            const bool differs = o.state != r.state || o.fault != r.fault;
            if (differs) {
                ++res.supervisor_differences;
                if (!prev_differs && res.supervisor_first.size() < kMaxOnsets)
                    res.supervisor_first.push_back({r.tick, r.state, o.state, r.fault, o.fault});
            }
            prev_differs = differs;
            res.recorded.add(r, have_prev ? &prev : nullptr);
            res.replayed.add(o, res.replayed.ticks > 0 ? &last_out : nullptr);
            last_out = o;
            if (out.is_open()) {
                TickRecord w = o;
                w.latency_us = r.latency_us;  // the timing is the recorded loop's
                w.compute_us = r.compute_us;
                out.append(w);
            }
            prev = r;
            have_prev = true;
        }
    }
    hand->finish();
    if (res.gaps > 0)
        res.warnings.push_back(std::to_string(res.gaps) +
                               " gap(s) in the tick numbers: the loop ran ticks the file does not hold, so "
                               "identity after the first gap is not expected");
    const ReadStatus& st = rd.status();
    res.damaged = st.tail != TailState::Clean || !st.gaps.empty();
    res.tail = st.tail == TailState::Clean ? "clean" : std::string(to_string(st.tail)) + ": " + st.message;
    if (!st.gaps.empty()) res.warnings.push_back(std::to_string(st.gaps.size()) + " damaged region(s) skipped");
    // Identical: the same valve output and the same supervisor state at every tick.
    res.identical = res.ticks > 0 && res.differing_ticks == 0 && res.supervisor_differences == 0;
    res.identity_expected = same_build && !plan.gains_overridden && !plan.controller_forced && plan.notes.empty() &&
                            res.gaps == 0 && !res.damaged && !mid_run && (res.ticks == 0 || res.recorded.ticks == res.ticks);
    res.rms_du = res.ticks > 0 ? std::sqrt(sum_du2 / static_cast<double>(res.ticks)) : 0.0;
    if (out.is_open()) {
        for (const GainEvent& g : gain_events)
            if (!plan.gains_overridden) out.append(make_event(g.tick, EventKind::GainChange, g.text));
        for (const EventRecord& e : state_events) out.append(e);  // arms hidden by a same-tick fault
        out.append(make_event(prev.tick, EventKind::Note, "replay of " + path));
        if (!out.close(true)) throw std::runtime_error("--record: " + out.error());
    }
    res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return res;
}

nlohmann::ordered_json replay_json(const ReplayResult& r) {
    nlohmann::ordered_json j;
    j["recording"] = r.path;
    j["identical"] = r.identical;
    j["identity_expected"] = r.identity_expected;
    j["ticks"] = r.ticks;
    j["differing_ticks"] = r.differing_ticks;
    j["max_abs_du"] = r.max_abs_du;
    j["rms_du"] = r.rms_du;
    j["first_diff_tick"] = r.first_diff_tick ? nlohmann::ordered_json(*r.first_diff_tick) : nlohmann::ordered_json();
    nlohmann::ordered_json sup;
    sup["differing_ticks"] = r.supervisor_differences;
    nlohmann::ordered_json onsets = nlohmann::ordered_json::array();
    for (const SupervisorDiff& d : r.supervisor_first)
        onsets.push_back({{"tick", d.tick},
                          {"recorded", {{"state", to_string(d.recorded_state)}, {"fault", to_string(d.recorded_fault)}}},
                          {"replayed", {{"state", to_string(d.replayed_state)}, {"fault", to_string(d.replayed_fault)}}}});
    sup["onsets"] = onsets;
    j["supervisor"] = sup;
    j["gain_changes"] = {{"replayed", r.gain_changes_replayed}, {"skipped", r.gain_changes_skipped}};
    j["gaps"] = r.gaps;
    j["metrics"] = {{"recorded", r.recorded.json(r.rate_hz)}, {"replayed", r.replayed.json(r.rate_hz)}};
    j["tail"] = r.tail;
    j["warnings"] = r.warnings;
    j["wall_seconds"] = r.wall_s;
    return j;
}

std::string replay_text(const ReplayResult& r) {
    std::ostringstream o;
    char buf[256];
    o << "replay of " << r.path << ": " << r.ticks << " ticks";
    std::snprintf(buf, sizeof buf, " (%.1f s at %.0f Hz) in %.3f s\n", static_cast<double>(r.ticks) / r.rate_hz, r.rate_hz,
                  r.wall_s);
    o << buf;
    if (r.identical) {
        o << "identical: every valve output is bit-identical to the recorded one\n";
    } else {
        std::snprintf(buf, sizeof buf, "differs: %llu of %llu valve outputs, max |du| %.6g V, rms du %.6g V, first at tick %llu\n",
                      static_cast<unsigned long long>(r.differing_ticks), static_cast<unsigned long long>(r.ticks),
                      r.max_abs_du, r.rms_du, static_cast<unsigned long long>(r.first_diff_tick.value_or(0)));
        o << buf;
        if (r.identity_expected) o << "(identity was expected: same build, config and gains)\n";
    }
    if (r.supervisor_differences > 0) {
        o << "supervisor: " << r.supervisor_differences << " tick(s) in another state or fault; where they part:\n";
        for (const SupervisorDiff& d : r.supervisor_first)
            o << "  tick " << d.tick << ": recorded " << to_string(d.recorded_state) << " (" << to_string(d.recorded_fault)
              << "), replayed " << to_string(d.replayed_state) << " (" << to_string(d.replayed_fault) << ")\n";
    } else {
        o << "supervisor: acts at the same ticks\n";
    }
    o << "gain changes: " << r.gain_changes_replayed << " replayed, " << r.gain_changes_skipped << " skipped\n\n";
    const nlohmann::json a = r.recorded.json(r.rate_hz), b = r.replayed.json(r.rate_hz);
    std::snprintf(buf, sizeof buf, "%-14s%14s%14s\n", "valve", "recorded", "replayed");
    o << buf;
    for (const char* k : {"armed_s", "mean_u", "rms_u", "std_u", "min_u", "max_u", "sat_frac", "faults"}) {
        std::snprintf(buf, sizeof buf, "%-14s%14.6g%14.6g\n", k, a[k].get<double>(), b[k].get<double>());
        o << buf;
    }
    for (const std::string& w : r.warnings) o << "\nnote: " << w;
    if (!r.warnings.empty()) o << "\n";
    if (r.tail != "clean") o << "the recording is damaged: " << r.tail << "\n";
    return o.str();
}

}  // namespace suspd::daemon
