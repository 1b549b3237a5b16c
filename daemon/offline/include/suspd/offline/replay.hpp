// `suspd replay`: a recording's inputs, flat out, through the same pipeline the loop ran
// (conversion, zeroing, estimator, controller, supervisor), compared output by output with
// what the loop wrote.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "suspd/config/daemon_config.hpp"
#include "suspd/config/scenario.hpp"
#include "suspd/drivers/channel_map.hpp"
#include "suspd/realtime/pipeline.hpp"
#include "suspd/recording/replay_input.hpp"

namespace suspd::daemon {

struct ReplayOptions {
    std::string config_file;             // instead of the recording's own config
    std::string gains_file;              // instead of the recorded gains
    std::vector<config::Override> sets;  // on top (gains.* included)
    std::string controller;              // every selection and arm uses this one
    std::string record;                  // write the replayed ticks here (a new recording)
};

// What the replay runs with, rebuilt from the header and the options.
struct ReplayPlan {
    drivers::ChannelMap map{};
    PipelineSpec spec{};
    nlohmann::json gains;                // as gains_json, for the output header
    std::string config_text;             // the effective config (origin run) for the output header
    bool gains_overridden = false;       // --gains, --set gains.*, --config: recorded gain changes skipped
    bool controller_forced = false;
    control::ControllerKind forced{};
    std::vector<std::string> notes;      // why identity is not expected, when it is not
};
// Throws config::ConfigError (a bad option, a config the header holds that no longer loads)
// or std::runtime_error (the header lacks what replay needs).
ReplayPlan plan_replay(const RecordedSetup& setup, const ReplayOptions& opt);

// Where the replayed supervisor parted from the recorded one.
struct SupervisorDiff {
    std::uint64_t tick = 0;
    LoopState recorded_state{}, replayed_state{};
    FaultCause recorded_fault{}, replayed_fault{};
};

// Valve-side figures of one side (recorded or replayed): in an input replay the measured
// signals are the recording's whatever the controller does, so these are what differs.
struct ValveFigures {
    std::uint64_t ticks = 0, armed_ticks = 0, saturated_ticks = 0, faults = 0;
    double sum_u = 0, sum_u2 = 0, min_u = 0, max_u = 0;
    void add(const TickRecord& r, const TickRecord* prev) noexcept;
    nlohmann::json json(double rate_hz) const;
};

struct ReplayResult {
    std::string path;
    bool identical = false;              // every u_out bit-identical, every state and fault the same
    bool identity_expected = false;      // same build, own config and gains, from tick 0, no gaps
    std::uint64_t ticks = 0;             // ticks compared
    std::uint64_t differing_ticks = 0;
    double max_abs_du = 0, rms_du = 0;   // V
    std::optional<std::uint64_t> first_diff_tick;
    std::uint64_t supervisor_differences = 0;  // ticks whose state or fault differ
    std::vector<SupervisorDiff> supervisor_first;  // where they start differing (first 20 onsets)
    std::uint64_t gain_changes_replayed = 0, gain_changes_skipped = 0;
    std::uint64_t gaps = 0;              // jumps in the tick numbers (ticks lost or a record stop/start)
    ValveFigures recorded{}, replayed{};
    double rate_hz = 0;
    std::vector<std::string> warnings;
    std::string tail;                    // clean, or how the file ends
    bool damaged = false;
    double wall_s = 0;
};

// Throws std::runtime_error: not a recording (the reader's reason), a header replay cannot
// use; config::ConfigError: the options. A damaged file replays as far as it reads.
ReplayResult replay_recording(const std::string& path, const ReplayOptions& opt);
nlohmann::ordered_json replay_json(const ReplayResult& r);
std::string replay_text(const ReplayResult& r);

}  // namespace suspd::daemon
