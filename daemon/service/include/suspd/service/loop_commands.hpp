// CommandHandler for the running daemon: requests from the socket and SIGHUP become loop
// commands (applied at a tick boundary); status comes from the loop's snapshots.
#pragma once
#include <mutex>
#include <string>

#include "suspd/config/daemon_config.hpp"
#include "suspd/protocol/command_handler.hpp"
#include "suspd/realtime/rt_loop.hpp"
#include "suspd/recording/recorder.hpp"

namespace suspd::daemon {

class LoopCommands final : public CommandHandler {
public:
    // \note Not real-time. `header_json` goes into every recording started from here. The
    // loop's pipeline must have been built with cfg.gains (they are the gains in force).
    LoopCommands(RtLoop& loop, Recorder& recorder, const config::DaemonConfig& cfg, std::string header_json);

    Reply status() override;
    Reply arm(const Origin& from = {}) override;
    Reply disarm(const Origin& from = {}) override;
    Reply reset(const Origin& from = {}) override;
    Reply controller(const std::string& name, const Origin& from = {}) override;
    Reply gains_set(const std::map<std::string, std::string>& kv, const Origin& from = {}) override;
    Reply gains_load(const std::string& file, const Origin& from = {}) override;
    Reply record_start(const std::string& file, const Origin& from = {}) override;
    Reply record_stop(const Origin& from = {}) override;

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
};

}  // namespace suspd::daemon
