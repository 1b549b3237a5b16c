// LoopCommands' side of an experiment (see loop_commands.hpp): start and stop over the
// socket, the marks into the recording, the end, the recording's stop and the report.
#include <spdlog/spdlog.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "suspd/config/experiment.hpp"
#include "suspd/config/scenario.hpp"
#include "suspd/service/loop_commands.hpp"
#include "suspd/service/recording_path.hpp"
#include "suspd/service/status_json.hpp"

namespace suspd::daemon {

namespace {

Reply refused(std::string why) { return {false, std::move(why), nullptr}; }

LoopCommand command(LoopCommand::Kind k) {
    LoopCommand c;
    c.kind = k;
    return c;
}

// A recording the experiment did not start (and so does not stop) is read by the report
// once two of the recorder's syncs have put the experiment's last blocks on disk; at most
// this long is waited for them (no syncs: recording.sync_s 0).
constexpr auto kSyncWait = std::chrono::seconds(5);

}  // namespace

LoopCommands::~LoopCommands() {
    if (report_thread_.joinable()) report_thread_.join();
    if (!loop_.experiment_active()) return;
    // The loop still plays plan_: have it let go before the plan is freed.
    std::lock_guard<std::mutex> request(request_mutex_);
    LoopCommand c = command(LoopCommand::Kind::StopExperiment);
    c.id = next_id_++;
    if (loop_.running() && loop_.post(c)) {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
        while (loop_.experiment_active() && std::chrono::steady_clock::now() < deadline)
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (loop_.experiment_active()) {
        spdlog::error("experiment: the loop did not let go of its plan; leaving it allocated");
        (void)plan_.release();  // a leak, rather than a plan freed under the loop
    }
}

void LoopCommands::set_report_maker(ReportMaker make) {
    std::lock_guard<std::mutex> g(experiment_mutex_);
    report_maker_ = std::move(make);
}

Reply LoopCommands::experiment_start(const std::string& file, const Origin& from) {
    // Until the last one is finished (ended, road home, recording closed, report made) no
    // other starts: it would share the recording that is about to be closed.
    auto busy = [&]() -> std::string {
        std::lock_guard<std::mutex> g(experiment_mutex_);
        if (loop_.experiment_active()) return "experiment " + run_.name + " is running: experiment stop first";
        if (run_.running) return "experiment " + run_.name + " is ending (the road on its way home); try again shortly";
        if (finishing_.load(std::memory_order_acquire))
            return "experiment " + run_.name + " is still being finished (its recording and report); try again shortly";
        return {};
    };
    if (std::string why = busy(); !why.empty()) return refused(why);

    // The file, its plan and its gains, before anything changes.
    config::ExperimentSpec spec;
    try {
        spec = config::load_experiment(file);  // a bare NAME resolves to config/experiments
    } catch (const config::ConfigError& e) {
        return refused(std::string("experiment: ") + e.what());
    }
    std::unique_ptr<ExperimentPlan> plan;
    try {
        plan = std::make_unique<ExperimentPlan>(make_experiment_plan(spec, cfg_.channels, cfg_.loop.rate_hz));
    } catch (const std::invalid_argument& e) {
        return refused(std::string(e.what()) + " (" + spec.file + ")");  // the planner names the experiment
    }
    control::Gains exp_gains{};
    const bool own_gains = !spec.gains_file.empty();
    if (own_gains) {
        try {
            exp_gains = config::load_gains_file(spec.gains_file);
        } catch (const config::ConfigError& e) {
            return refused("experiment " + spec.name + ": gains_file: " + e.what());
        }
    }

    std::lock_guard<std::mutex> request(request_mutex_);
    if (std::string why = busy(); !why.empty()) return refused(why);
    // What the loop would refuse, said before the gains change and a recording is created
    // (the loop still has the last word: a refusal there undoes both).
    const LoopSnapshot s = fresh_snapshot();
    if (s.tick != 0) {
        if (!s.road_servo) return refused("experiment " + spec.name + ": the loop drives no road servo");
        if (s.state != LoopState::Idle)
            return refused("experiment " + spec.name + ": it starts from IDLE (now " + to_string(s.state) + ")" +
                           (s.state == LoopState::Fault ? ": reset first" : ": disarm first"));
        if (!s.zeroed) return refused("experiment " + spec.name + ": the sensors are still being zeroed; wait for READY");
    }
    const control::Gains old_gains = gains_;
    auto restore_gains = [&] {
        if (own_gains) apply_gains(old_gains, "experiment " + spec.name + " not started: gains restored", from);
    };
    if (own_gains) {
        const Reply g = apply_gains(exp_gains, "experiment " + spec.name + ": gains_file " + spec.gains_file, from);
        if (!g.ok) return refused("experiment " + spec.name + ": its gains_file " + spec.gains_file + ": " + g.error);
    }

    std::lock_guard<std::mutex> record(record_mutex_);
    std::string recording;
    bool own_recording = false;
    if (rec_.recording()) {
        recording = rec_.path();  // the operator's recording takes the experiment too
    } else {
        const std::time_t now = std::time(nullptr);
        RecordingPath where = recording_path(cfg_.recording.dir, experiment_recording_name(spec.name, now));
        // Two experiments in one second: the next free name (the file is still created O_EXCL).
        std::error_code ec;
        for (int n = 2; n <= 99 && where.ok() && std::filesystem::exists(where.path, ec); ++n)
            where = recording_path(cfg_.recording.dir, experiment_recording_name(spec.name, now, n));
        if (!where.ok()) {
            restore_gains();
            return refused("experiment " + spec.name + ": " + where.error);
        }
        // The daemon's header as `record start` writes it, and the experiment as run.
        nlohmann::json h = nlohmann::json::parse(header_now(), nullptr, false);
        if (!h.is_object()) h = nlohmann::json::object();
        h["experiment"] = {{"name", spec.name}, {"file", spec.file}, {"text", spec.text}};
        if (!rec_.start(where.path, h.dump())) {
            restore_gains();
            return refused("experiment " + spec.name + ": cannot record to " + where.path + ": " + rec_.last_error());
        }
        recording = where.path;
        own_recording = true;
    }

    if (plan_in_doubt_ && plan_) retired_plans_.push_back(std::move(plan_));
    plan_in_doubt_ = false;
    plan_ = std::move(plan);  // the loop holds no plan now (checked above, under request_mutex_)
    LoopCommand c = command(LoopCommand::Kind::StartExperiment);
    c.plan = plan_.get();
    Reply r = send(c, "experiment start");
    // A reply that came too late may still mean the loop took it: the loop decides.
    if (!r.ok && !loop_.experiment_active()) {
        plan_in_doubt_ = true;  // refused, withdrawn, or taken and still to come: keep it alive
        if (own_recording) {
            rec_.stop();
            std::error_code ec;
            std::filesystem::remove(recording, ec);  // ours, created just now (O_EXCL), holds nothing
        }
        restore_gains();
        return r;
    }
    const std::uint64_t tick = r.ok ? r.data["tick"].get<std::uint64_t>() : loop_.ticks();
    {
        std::lock_guard<std::mutex> g(experiment_mutex_);
        run_ = ExperimentRun{};
        run_.name = spec.name;
        run_.file = spec.file;
        run_.recording = recording;
        run_.own_recording = own_recording;
        run_.running = true;
        run_.run = ++runs_started_;
        run_.report_state = report_maker_ ? "pending" : "none";
    }
    event(tick, EventKind::Note, "experiment start by " + from.who + ": " + spec.file);
    spdlog::info("experiment {} ({}) started at tick {} by {}: {} segments, {:.1f} s planned, recording {}", spec.name,
                 spec.file, tick, from.who, plan_->segments.size(),
                 static_cast<double>(plan_->total_ticks()) / plan_->rate_hz, recording);
    Reply ok;
    ok.data = {{"name", spec.name},
               {"file", spec.file},
               {"recording", recording},
               {"tick", tick},
               {"segments", plan_->segments.size()},
               {"planned_s", static_cast<double>(plan_->total_ticks()) / plan_->rate_hz}};
    if (own_gains) ok.data["gains"] = gains_json(gains());
    return ok;
}

Reply LoopCommands::experiment_stop(const Origin& from) {
    std::lock_guard<std::mutex> request(request_mutex_);
    Reply r = send(command(LoopCommand::Kind::StopExperiment), "experiment stop");
    if (!r.ok) return r;
    const std::uint64_t tick = r.data["tick"].get<std::uint64_t>();
    event(tick, EventKind::Note, "experiment stop by " + from.who);
    spdlog::info("experiment stop at tick {} by {}: the road ramps home", tick, from.who);
    return r;
}

LoopSnapshot LoopCommands::fresh_snapshot() {
    // Snapshots come ten times a second: the last one drained may predate a change that
    // has already been answered (a disarm, the end of zeroing).
    const std::uint64_t after = loop_.ticks();
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    LoopSnapshot s = refresh();
    while (s.tick <= after && loop_.running() && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        s = refresh();
    }
    return s;
}

void LoopCommands::drain_marks(std::uint64_t tick) {
    LoopMark m;
    while (loop_.poll_mark(m)) {
        const std::string text(m.text);
        spdlog::info("experiment: {} (tick {})", text, m.tick);
        event(m.tick, EventKind::Experiment, text);
    }
    const std::uint64_t drops = loop_.mark_drops();
    if (drops != mark_drops_seen_) {
        const std::string what =
            "experiment: " + std::to_string(drops - mark_drops_seen_) + " mark(s) lost (the loop's mark queue was full)";
        spdlog::warn("{}", what);
        event(tick, EventKind::Note, what);
        mark_drops_seen_ = drops;
    }
}

namespace {
std::string end_text(const ExperimentProgress& p) {
    const std::string reason = p.end_reason != nullptr && p.end_reason[0] != '\0' ? p.end_reason : "unknown";
    std::string t = reason;
    if (p.end_fault != FaultCause::None) t += std::string(" (fault ") + to_string(p.end_fault) + ")";
    if (reason != "done" && p.end_segment > 0)  // where it stopped short
        t += " in segment " + std::to_string(p.end_segment) + "/" + std::to_string(p.segments);
    return t;
}
}  // namespace

void LoopCommands::pump() {
    // Marks after the snapshot: the loop pushed an end's mark before it published the
    // snapshot that says the experiment ended, so that mark is drained here too.
    const LoopSnapshot s = refresh();
    drain_marks(s.tick);
    std::string recording;
    bool own = false;
    {
        std::lock_guard<std::mutex> g(experiment_mutex_);
        if (!run_.running || s.experiment.runs < run_.run || s.experiment.active) return;
        if (s.road_cmd != 0.0) return;  // ended, the road still on its way home
        run_.running = false;
        recording = run_.recording;
        own = run_.own_recording;
        finishing_.store(own || report_maker_, std::memory_order_release);  // no start in between (busy())
        const bool failed = s.experiment.end_fault != FaultCause::None;
        if (failed)
            spdlog::error("experiment {} ended: {}; the road is home, the valve safe", run_.name, end_text(s.experiment));
        else
            spdlog::info("experiment {} ended: {}; the road is home", run_.name, end_text(s.experiment));
        if (!report_maker_) {
            run_.report_error = "no report is made by this daemon (suspd report " + recording + " makes one)";
            if (!own) return;  // nothing to finish
        }
    }
    // The previous finish has ended (no experiment starts before it has): joined at once.
    if (report_thread_.joinable()) report_thread_.join();
    const std::uint64_t syncs = rec_.health().syncs;
    report_thread_ = std::thread([this, recording, own, syncs] { finish_experiment(recording, own, syncs); });
}

void LoopCommands::finish_experiment(std::string recording, bool own_recording, std::uint64_t syncs_at_end) {
    if (own_recording) {
        std::lock_guard<std::mutex> record(record_mutex_);
        if (rec_.recording() && rec_.path() == recording) {
            const RecordingSummary s = rec_.stop();
            if (s.ok)
                spdlog::info("recording {}: {} ticks, {} events, {} dropped", s.path, s.ticks, s.events, s.tick_drops);
            else
                spdlog::error("recording {}: {}", s.path, s.error);
        }
    } else {
        // The operator's recording goes on: wait until what it holds of the experiment is on
        // disk (two syncs after the end), or it stopped, or kSyncWait (the reader stops at a
        // torn tail, should the last blocks still be missing).
        const auto deadline = std::chrono::steady_clock::now() + kSyncWait;
        while (std::chrono::steady_clock::now() < deadline && rec_.recording() && rec_.path() == recording &&
               rec_.health().syncs < syncs_at_end + 2)
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ReportMaker make;
    {
        std::lock_guard<std::mutex> g(experiment_mutex_);
        make = report_maker_;
    }
    if (make) {
        std::vector<std::string> files;
        std::string error;
        try {
            files = make(recording);
        } catch (const std::exception& e) {
            error = e.what();
            if (error.empty()) error = "the report failed (no reason given)";
        } catch (...) {
            error = "the report failed: unknown exception";
        }
        std::lock_guard<std::mutex> g(experiment_mutex_);
        if (error.empty()) {
            run_.report_state = "done";
            run_.report_files = files;
            spdlog::info("experiment {}: report written ({} file(s), next to {})", run_.name, files.size(), recording);
        } else {
            run_.report_state = "failed";
            run_.report_error = error;
            spdlog::error("experiment {}: no report: {}", run_.name, error);
        }
    }
    finishing_.store(false, std::memory_order_release);
}

void LoopCommands::pump_after_stop() {
    const LoopSnapshot s = loop_.final_snapshot();
    drain_marks(s.tick);
    std::lock_guard<std::mutex> g(experiment_mutex_);
    if (!run_.running) return;
    run_.running = false;
    spdlog::warn("experiment {} ended as the daemon stopped: {}; no report made (suspd report {} makes one)", run_.name,
                 end_text(s.experiment), run_.recording);
    if (run_.report_state == "pending") run_.report_state = "none";
    run_.report_error = "the daemon stopped before the report was made";
}

nlohmann::json LoopCommands::experiment_status(nlohmann::json progress) const {
    std::lock_guard<std::mutex> g(experiment_mutex_);
    const bool any = !run_.file.empty();
    auto or_null = [&](const std::string& v) { return any ? nlohmann::json(v) : nlohmann::json(nullptr); };
    progress["name"] = or_null(run_.name);
    progress["file"] = or_null(run_.file);
    progress["recording"] = or_null(run_.recording);
    progress["report"] = {{"state", run_.report_state},
                          {"files", run_.report_files},
                          {"error", run_.report_error.empty() ? nlohmann::json(nullptr) : nlohmann::json(run_.report_error)}};
    return progress;
}

}  // namespace suspd::daemon
