// A daemon run on the simulated bench written to a recording, tick by tick as RtLoop runs
// it (commands at a tick boundary, arming once zeroed), with scripted commands: the
// recordings replay is tested on, made in-process and deterministic.
#pragma once
#include <functional>
#include <string>

#include "suspd/config/daemon_config.hpp"
#include "suspd/config/gains_text.hpp"
#include "suspd/realtime/pipeline.hpp"
#include "suspd/recording/recording.hpp"
#include "suspd/service/backend.hpp"
#include "suspd/service/status_json.hpp"

namespace suspd::test {

struct RecordingRig {
    config::DaemonConfig cfg;
    std::unique_ptr<drivers::Daq> daq;
    std::unique_ptr<daemon::Pipeline> pipe;
    daemon::RecordingWriter writer;
    nlohmann::json header;

    explicit RecordingRig(std::vector<config::Override> sets = {}) {
        sets.push_back({"channels.zero_samples", "50"});
        // The scenario's road plays by itself, so the plant moves without an experiment.
        sets.insert(sets.begin(), {"sim.road", "scenario"});
        cfg = config::load_daemon_config(std::string(SUSPD_SOURCE_DIR) + "/config/sim.yaml", sets);
        daq = daemon::make_daq(cfg, "sim");
        daq->open(cfg.channels);
        pipe = std::make_unique<daemon::Pipeline>(*daq, cfg.channels, daemon::pipeline_spec(cfg));
        header = daemon::recording_header(cfg, "sim", &daq->ai_slots());
    }

    // Runs ticks [0, n); before tick k, `commands(k, rig)` may arm, disarm, select or change
    // gains (use gains() to record a change as the daemon does). `missed(k)` fakes late ticks.
    void run(const std::string& path, std::uint64_t n,
             const std::function<void(std::uint64_t, RecordingRig&)>& commands = {},
             const std::function<std::uint32_t(std::uint64_t)>& missed = {}, std::uint64_t first = 0) {
        REQUIRE(writer.open(path, header.dump(), daemon::RecordingWriter::OpenMode::Truncate));
        bool armed_once = false;
        for (std::uint64_t k = 0; k < n; ++k) {
            tick_ = k;
            if (commands) commands(k, *this);
            const std::uint32_t m = missed ? missed(k) : 0;
            const daemon::TickRecord& r = pipe->tick().run(k, static_cast<std::int64_t>(k) * 1'000'000, 0, m);
            if (!armed_once && pipe->tick().zeroed()) {
                armed_once = true;
                pipe->tick().arm(nullptr);  // arm_when_ready
            }
            if (k >= first) REQUIRE(writer.append(r));
        }
        REQUIRE(writer.close());
    }

    // A gain change as LoopCommands records it: the changed gains, then who asked.
    void gains(const std::vector<config::Override>& kv) {
        const control::Gains before = pipe->gains();
        const control::Gains after = config::apply_gain_overrides(before, kv);
        pipe->set_gains(after);
        writer.append(daemon::make_event(tick_, daemon::EventKind::GainChange,
                                         config::gains_change_text(before, after) + " <- test: gains set"));
    }

private:
    std::uint64_t tick_ = 0;
};

}  // namespace suspd::test
