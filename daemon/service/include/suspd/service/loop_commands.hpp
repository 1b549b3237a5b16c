// CommandHandler for the running daemon: requests from the socket and SIGHUP become loop
// commands (applied at a tick boundary); status comes from the loop's snapshots. An
// experiment (experiment_start) runs in the loop; this side loads it, records it, carries
// its marks into the recording (pump) and, once it has ended and the road is home, finishes
// its recording and makes its report on a thread of its own.
#pragma once
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "suspd/config/daemon_config.hpp"
#include "suspd/protocol/command_handler.hpp"
#include "suspd/realtime/experiment_plan.hpp"
#include "suspd/realtime/rt_loop.hpp"
#include "suspd/recording/recorder.hpp"

namespace suspd::daemon {

class LoopCommands final : public CommandHandler {
public:
    // \note Not real-time. `header_json` goes into every recording started from here. The
    // loop's pipeline must have been built with cfg.gains (they are the gains in force).
    LoopCommands(RtLoop& loop, Recorder& recorder, const config::DaemonConfig& cfg, std::string header_json);
    // Joins the report thread. A plan the loop may still hold is stopped first (or, should the
    // loop not let go of it, left allocated rather than freed under it).
    ~LoopCommands() override;
    LoopCommands(const LoopCommands&) = delete;
    LoopCommands& operator=(const LoopCommands&) = delete;

    Reply status() override;
    Reply arm(const Origin& from = {}) override;
    Reply disarm(const Origin& from = {}) override;
    Reply reset(const Origin& from = {}) override;
    Reply controller(const std::string& name, const Origin& from = {}) override;
    Reply gains_set(const std::map<std::string, std::string>& kv, const Origin& from = {}) override;
    Reply gains_load(const std::string& file, const Origin& from = {}) override;
    Reply record_start(const std::string& file, const Origin& from = {}) override;
    Reply record_stop(const Origin& from = {}) override;
    // FILE: a NAME of config/experiments or a path. Refused while one runs or the last one's
    // recording and report are still being finished, outside IDLE, without a road servo, and
    // with the loader's or the planner's message for a file the bench cannot run. Applies the
    // experiment's gains_file, records into recording.dir/<name>-<UTC stamp>.suspd unless a
    // recording is running, then starts it in the loop.
    Reply experiment_start(const std::string& file, const Origin& from = {}) override;
    Reply experiment_stop(const Origin& from = {}) override;

    // Makes the end report of an experiment from its recording: the files it wrote, or throws
    // with why. Runs on the report thread. Unset: no report is made (status says "none").
    using ReportMaker = std::function<std::vector<std::string>(const std::string& recording)>;
    void set_report_maker(ReportMaker make);

    // Call often from the main thread (it never blocks for long): the experiment's marks into
    // the recording as Experiment events, lost marks noted, and the end of an experiment
    // started here once the road is home (logged; the recording stopped if the experiment
    // started it, and the report made, both on the report thread).
    void pump();
    // Once the loop has stopped, before the recording closes: the last marks (the loop's
    // "experiment end reason=stopped" when it stopped mid-experiment) and the end logged.
    // No report is started any more (`suspd report` makes it from the recording).
    void pump_after_stop();

    // SIGHUP: reload the gains from the config (or its gains file).
    Reply reload_gains(const Origin& from = {"SIGHUP"});
    // Drain the loop's snapshots (call often from the main thread); returns the latest,
    // without the latency figures (cheap). refresh_with_figures() adds them (O(bins)).
    LoopSnapshot refresh();
    LoopSnapshot refresh_with_figures();
    std::string status_line();  // for systemd STATUS=
    control::Gains gains() const;

private:
    Reply send(LoopCommand c, const std::string& what);
    Reply state_change(LoopCommand c, const std::string& what, const Origin& from);
    Reply apply_gains(const control::Gains& g, const std::string& source, const Origin& from);
    void event(std::uint64_t tick, EventKind kind, const std::string& text);
    std::string header_now();
    LoopSnapshot fresh_snapshot();  // one the loop published after the call (at most ~1 s)
    void drain_marks(std::uint64_t tick);
    void finish_experiment(std::string recording, bool own_recording, std::uint64_t syncs_at_end);
    nlohmann::json experiment_status(nlohmann::json progress) const;

    RtLoop& loop_;
    Recorder& rec_;
    config::DaemonConfig cfg_;
    std::string header_;
    // One request at a time: the command queue has one producer, and a gain change is
    // merged into the gains in force and applied under this lock, so changes cannot race.
    mutable std::mutex request_mutex_;
    // The gains in force: those the loop confirmed last. Changed only under request_mutex_,
    // read under gains_mutex_ alone, so status never waits behind a request.
    control::Gains gains_;
    mutable std::mutex gains_mutex_;
    std::mutex snapshot_mutex_;
    std::mutex event_mutex_;
    LoopSnapshot last_{};
    std::uint64_t next_id_ = 1;

    // The experiment started from here (the last one). The plan is what the loop plays: it is
    // replaced only while the loop holds none (RtLoop::experiment_active() false).
    struct ExperimentRun {
        std::string name, file, recording;
        bool own_recording = false;   // started for the experiment: stopped at its end
        bool running = false;         // started, its end not handled yet
        std::uint64_t run = 0;        // its number in the loop (ExperimentProgress::runs)
        std::string report_state = "none";  // none | pending | done | failed
        std::vector<std::string> report_files;
        std::string report_error;
    };
    std::unique_ptr<ExperimentPlan> plan_;
    // A start the loop took but did not answer in time may still be applied later: its plan
    // is never freed (rare: a loop stalled for seconds between taking and applying it).
    bool plan_in_doubt_ = false;
    std::vector<std::unique_ptr<ExperimentPlan>> retired_plans_;
    std::uint64_t runs_started_ = 0;      // under request_mutex_
    mutable std::mutex experiment_mutex_;  // run_, report_maker_ (after request_ and record_mutex_)
    ExperimentRun run_;
    ReportMaker report_maker_;
    std::atomic<bool> finishing_{false};  // the report thread is at work
    std::thread report_thread_;           // started and joined by the main thread (pump)
    // Recording start and stop decisions (the socket's requests, the experiment's start and
    // the report thread's stop), so that the experiment's end never stops another recording.
    std::mutex record_mutex_;
    std::uint64_t mark_drops_seen_ = 0;    // the main thread's
};

}  // namespace suspd::daemon
