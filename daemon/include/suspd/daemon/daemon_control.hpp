// LoopControl for the running daemon: requests from the socket and SIGHUP become
// loop commands (applied at a tick boundary); status comes from the loop's snapshots.
#pragma once
#include <chrono>
#include <mutex>
#include <string>

#include "suspd/config/daemon_config.hpp"
#include "suspd/daemon/loop_control.hpp"
#include "suspd/daemon/recorder.hpp"
#include "suspd/daemon/rt_loop.hpp"

namespace suspd::daemon {

class DaemonControl final : public LoopControl {
public:
    // \note Not real-time. `header_json` goes into every recording started from here.
    DaemonControl(RtLoop& loop, Recorder& recorder, const config::DaemonConfig& cfg, std::string header_json);

    Reply status() override;
    Reply arm() override;
    Reply disarm() override;
    Reply reset() override;
    Reply controller(const std::string& name) override;
    Reply gains_set(const std::map<std::string, std::string>& kv) override;
    Reply gains_load(const std::string& file) override;
    Reply record_start(const std::string& file) override;
    Reply record_stop() override;

    // SIGHUP: reload the gains from the config (or its gains file).
    Reply reload_gains();
    // Drain the loop's snapshots (call often from the main thread); returns the latest.
    LoopSnapshot refresh();
    std::string status_line();  // for systemd STATUS=

private:
    Reply send(LoopCommand c, const char* what);
    Reply apply_gains(const control::Gains& g, const std::string& source);
    void event(std::uint64_t tick, EventKind kind, const std::string& text);

    RtLoop& loop_;
    Recorder& rec_;
    config::DaemonConfig cfg_;
    std::string header_;
    std::mutex request_mutex_;   // one request in flight (the command queue has one producer)
    std::mutex snapshot_mutex_;
    std::mutex event_mutex_;
    LoopSnapshot last_{};
    std::uint64_t next_id_ = 1;
};

// The JSON of a snapshot: state, tick, controller, gains, latency, overruns, drops, last fault.
nlohmann::json snapshot_json(const LoopSnapshot& s, double rate_hz);
nlohmann::json gains_json(const control::Gains& g);

}  // namespace suspd::daemon
