// The daemon's configuration (config/bench.yaml for the bench, config/sim.yaml for the
// simulated bench): every key has a type, unit, default and bounds; unknown keys are errors.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "suspd/config/error.hpp"
#include "suspd/config/supervisor_limits.hpp"
#include "suspd/control/estimator.hpp"
#include "suspd/control/iso2631.hpp"
#include "suspd/control/types.hpp"
#include "suspd/drivers/channel_map.hpp"
#include "suspd/sim/servo.hpp"

namespace suspd::config {

struct LoopSettings {
    double rate_hz = 1000.0;
    int priority = 80;          // SCHED_FIFO priority
    int cpu = -1;               // CPU to pin the loop thread to (-1: none)
    std::string controller = "smc-ndob";  // selected at start (armed only on request)
    int prefault_stack_kib = 512;
    int prefault_heap_kib = 4096;
};

struct SocketSettings {
    std::string path = "/run/suspd/control.sock";
    std::string group;          // chown the socket to this group (empty: leave it)
};

struct RecordingSettings {
    std::string dir = "/var/lib/suspd/recordings";  // absolute; socket `record start` writes only here
    int queue_ticks = 65536;    // telemetry queue capacity (ticks)
    int block_ticks = 256;      // ticks per recording block
    double sync_s = 1.0;        // fdatasync at least this often: a power loss loses at most this (0: at stop only)
};

struct SimSettings {
    std::string scenario = "paper-bump";
    bool repeat = true;          // the road repeats when the daemon outlives the scenario
    // servo: the road plate follows the road servo's commands (channels.road_servo), as on the
    // bench: at rest unless an experiment plays. scenario: the scenario's road plays by itself
    // and the road servo is not simulated (no experiments).
    std::string road = "servo";
    std::string plant_file;      // a plant file (suspd identify's) over the scenario's plant; resolved
    sim::ServoParams servo{};    // `servo:` the road plate's drive (bandwidth_hz, damping)
};

// `web:` what `suspd web` (a separate, unprivileged process) serves and how it is guarded.
struct WebSettings {
    std::string listen;      // "HOST:PORT" (web_listen.hpp); empty: the page is off
    std::string token_file;  // the bearer token's file (resolved like gains_file); needed off loopback
};

struct DaemonConfig {
    std::string file;           // the file loaded (SIGHUP reloads it)
    std::vector<std::string> files;  // it and what it `extends:`, the extending file first
    // The effective config as YAML: the files merged, --set applied, gains_file resolved
    // (goes into every recording's header; comments are not kept).
    std::string text;
    std::string backend = "comedi";
    drivers::ChannelMap channels{};
    LoopSettings loop{};
    control::DesignModel model{};
    control::Gains gains{};
    std::string gains_file;     // when set, gains come from (and SIGHUP reloads) this file
    control::EstimatorParams estimator{};
    SupervisorLimits supervisor{};
    SocketSettings socket{};
    RecordingSettings recording{};
    SimSettings sim{};
    WebSettings web{};
    // `metrics.weighting`: what `suspd report` weights bench recordings with; Annex A's
    // Wk by default (it needs recordings at >= 500 Hz, control::min_sample_rate).
    control::Weighting metrics_weighting = control::Weighting::Iso2631Wk;
    // Where the values a start-up refusal names were set (kNamedKeys): "file:line", or
    // "--set"; absent when the default is in force. key_origin() words it.
    std::map<std::string, std::string> origins;
};

// The keys whose origin is kept: what the daemon names when it refuses to start.
inline constexpr const char* kNamedKeys[] = {"daq.backend", "daq.device", "loop.priority", "socket.group",
                                             "recording.dir"};
// "config/bench.yaml:47: loop.priority", "(--set) loop.priority", or "loop.priority (the
// default; not set in config/bench.yaml)".
std::string key_origin(const DaemonConfig& cfg, const std::string& key);

// A daemon config shipped with suspd ("sim.yaml", "bench.yaml"): $SUSPD_CONFIG_DIR/NAME, else
// the source tree's config/NAME (a build run from its tree), else the installed one
// (/etc/suspd/NAME). The path, whether or not the file exists.
std::string shipped_config_file(const std::string& name);

// Throws ConfigError with file:line:col, key and allowed range, and nothing else.
// `extends: FILE` (relative to the file saying it) starts from another daemon config:
// mappings merge key by key, the extending file's keys win, lists are replaced whole.
DaemonConfig load_daemon_config(const std::string& path, const std::vector<Override>& sets = {});
// Re-reads only the gains (SIGHUP): from gains_file if set, else the config file's `gains:`.
control::Gains reload_gains(const DaemonConfig& cfg);
// Validates gains given as key=value strings (socket `gains set`) on top of `base`;
// the error names the key and the allowed range, exactly like the files. Table-driven
// (control/gain_table.hpp): a new gain needs no change here.
control::Gains apply_gain_overrides(const control::Gains& base, const std::vector<Override>& kv);

}  // namespace suspd::config
