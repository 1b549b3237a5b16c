#include "suspd/config/daemon_config.hpp"

#include <filesystem>

#include "config_tree.hpp"
#include "schema.hpp"
#include "suspd/config/plant_file.hpp"
#include "suspd/config/scenario.hpp"
#include "suspd/config/web_listen.hpp"

namespace suspd::config {

using detail::Range;
using detail::Reader;

namespace {

void read_daq(Reader& top, DaemonConfig& c) {
    Reader daq = top.section("daq");
    c.backend = daq.choice("backend", c.backend, {"comedi", "sim"});
    c.channels.device = daq.string("device", c.channels.device);
    c.channels.board = daq.string("board", c.channels.board);
    c.channels.calibration_file = daq.string("calibration_file", c.channels.calibration_file);
    // Only a loopback test rig, whose second process drives the same AI/AO, turns this off.
    c.channels.lock_subdevices = daq.boolean("lock_subdevices", c.channels.lock_subdevices);
    daq.finish();

    detail::bench_wiring_defaults(c.channels);
    Reader ch = top.section("channels");
    detail::read_channels(ch, c.channels);
    // Board-independent checks here (two counters: the 6229's, and so the bench's);
    // channel counts of the actual board are checked when the device opens.
    const std::string why = drivers::check_channel_map(c.channels, 2, 32, 32);
    if (!why.empty()) ch.fail("", why);
}

void read_loop_and_model(Reader& top, DaemonConfig& c) {
    Reader loop = top.section("loop");
    c.loop.rate_hz = loop.number("rate", c.loop.rate_hz, Range::closed(10, 20000), "Hz");
    c.loop.priority = static_cast<int>(loop.integer("priority", c.loop.priority, 1, 99));
    c.loop.cpu = static_cast<int>(loop.integer("cpu", c.loop.cpu, -1, 1023));
    c.loop.controller = loop.choice("controller", c.loop.controller, {"passive", "smc", "smc-ndob"});
    c.loop.prefault_stack_kib = static_cast<int>(loop.integer("prefault_stack_kib", c.loop.prefault_stack_kib, 0, 65536));
    c.loop.prefault_heap_kib = static_cast<int>(loop.integer("prefault_heap_kib", c.loop.prefault_heap_kib, 0, 1 << 20));
    loop.finish();

    Reader model = top.section("model");
    detail::read_design_model(model, c.model);
    model.finish();
}

void read_gains_and_estimator(Reader& top, DaemonConfig& c) {
    c.gains_file = top.string("gains_file", "");
    if (!c.gains_file.empty()) {
        // Relative to the file that names it (under `extends:`, maybe not the one loaded).
        const std::filesystem::path g(c.gains_file);
        if (g.is_relative())
            c.gains_file = (std::filesystem::path(top.file_of("gains_file")).parent_path() / g).string();
        if (top.has("gains")) top.fail("gains", "give either gains_file or gains, not both");
        c.gains = load_gains_file(c.gains_file);
    }
    Reader gains = top.section("gains");
    detail::read_gains(gains, c.gains);
    gains.finish();

    Reader est = top.section("estimator");
    detail::read_estimator(est, c.estimator);
    est.finish();
}

void read_supervisor(Reader& top, SupervisorLimits& s) {
    Reader sup = top.section("supervisor");
    s.enabled = sup.boolean("enabled", s.enabled);
    s.rattle_space = sup.number("rattle_space", s.rattle_space, Range::above(0), "m");
    s.deflection_frac = sup.number("deflection_frac", s.deflection_frac, Range::closed(0.05, 2.0), "of rattle_space");
    s.acc_limit = sup.number("acc_limit", s.acc_limit, Range::above(0), "m/s^2");
    s.position_limit = sup.number("position_limit", s.position_limit, Range::above(0), "m");
    // Durations in seconds (SupervisorLimits): a limit means the same at any loop rate.
    s.stuck_s = sup.number("stuck_s", s.stuck_s, Range::at_least(0), "s (0: off)");
    s.max_consecutive_overruns =
        static_cast<int>(sup.integer("max_consecutive_overruns", s.max_consecutive_overruns, 1, 1000000));
    s.max_saturated_s = sup.number("max_saturated_s", s.max_saturated_s, Range::at_least(0), "s (0: off)");
    s.max_gap_s = sup.number("max_gap_s", s.max_gap_s, Range::above(0), "s");
    s.max_daq_errors = static_cast<int>(sup.integer("max_daq_errors", s.max_daq_errors, 1, 1000));
    sup.finish();
}

void read_service(Reader& top, DaemonConfig& c) {
    Reader sock = top.section("socket");
    c.socket.path = sock.string("path", c.socket.path);
    c.socket.group = sock.string("group", c.socket.group);
    sock.finish();

    Reader rec = top.section("recording");
    c.recording.dir = rec.string("dir", c.recording.dir);
    // Socket requests are confined to it (record start): it must not depend on the cwd.
    if (c.recording.dir.empty() || c.recording.dir[0] != '/')
        rec.fail("dir", "'" + c.recording.dir + "' is not an absolute path");
    c.recording.queue_ticks = static_cast<int>(rec.integer("queue_ticks", c.recording.queue_ticks, 1024, 1 << 24));
    if ((c.recording.queue_ticks & (c.recording.queue_ticks - 1)) != 0)
        rec.fail("queue_ticks", "must be a power of two");
    c.recording.block_ticks = static_cast<int>(rec.integer("block_ticks", c.recording.block_ticks, 1, 65536));
    c.recording.sync_s = rec.number("sync_s", c.recording.sync_s, Range::closed(0, 3600), "s (0: at stop only)");
    rec.finish();

    Reader simr = top.section("sim");
    c.sim.scenario = simr.string("scenario", c.sim.scenario);
    c.sim.repeat = simr.boolean("repeat", c.sim.repeat);
    c.sim.road = simr.choice("road", c.sim.road, {"servo", "scenario"});
    Reader servo = simr.section("servo");
    // The road plate's drive as the simulated bench models it (sim/servo.hpp).
    auto& sv = c.sim.servo;
    sv.bandwidth_hz = servo.number("bandwidth_hz", sv.bandwidth_hz, Range{0, 1000, true, false}, "Hz");
    sv.damping = servo.number("damping", sv.damping, Range{0, 10, true, false}, "");
    servo.finish();
    c.sim.plant_file = simr.string("plant_file", c.sim.plant_file);
    if (!c.sim.plant_file.empty()) {
        // Relative to the file that names it, as gains_file.
        const std::filesystem::path pf(c.sim.plant_file);
        if (pf.is_relative())
            c.sim.plant_file = (std::filesystem::path(simr.file_of("plant_file")).parent_path() / pf).string();
        if (c.backend == "sim") (void)load_plant_file(c.sim.plant_file);  // its own file:line errors
    }
    // On the simulated bench the scenario is part of the config: a wrong name is this
    // file's error, at this key, not a failure later at start-up.
    if (c.backend == "sim") {
        try {
            (void)resolve_scenario(c.sim.scenario);
        } catch (const ConfigError& e) {
            simr.fail("scenario", e.what());
        }
    }
    simr.finish();
}

void read_metrics_section(Reader& top, DaemonConfig& c) {
    // Not checked against loop.rate: the daemon computes no weighted figures itself, and
    // slower test rigs (the VM's 100-200 Hz) are valid configs; a recording slower than
    // control::min_sample_rate is refused when it is weighted (WeightingFilter).
    Reader met = top.section("metrics");
    detail::read_metrics(met, c.metrics_weighting);
    met.finish();
}

void read_web(Reader& top, DaemonConfig& c) {
    Reader web = top.section("web");
    // YAML reads an unquoted [::1]:8080 as a list: say what to write instead of "expected a string".
    if (const YAML::Node& n = web.node(); n && n.IsMap() && n["listen"] && n["listen"].IsSequence())
        web.fail("listen", "an IPv6 address must be quoted: listen: \"[::1]:8080\"");
    c.web.listen = web.string("listen", c.web.listen);
    c.web.token_file = web.string("token_file", c.web.token_file);
    if (!c.web.token_file.empty()) {
        // Relative to the file that names it, as gains_file. Read by `suspd web` at start,
        // not here: the daemon itself has no business with it.
        const std::filesystem::path tf(c.web.token_file);
        if (tf.is_relative())
            c.web.token_file = (std::filesystem::path(web.file_of("token_file")).parent_path() / tf).string();
    }
    if (!c.web.listen.empty()) {
        std::string why;
        const auto addr = parse_web_listen(c.web.listen, &why);
        if (!addr) web.fail("listen", why);
        // Anyone who can reach the port can arm the bench: off this machine, only with a token.
        if (!addr->loopback && c.web.token_file.empty())
            web.fail("listen", "'" + c.web.listen +
                                   "' is reachable from other machines: set web.token_file too (a file "
                                   "holding a secret of at least 16 characters, chmod 600)");
    }
    web.finish();
}

// Where each of kNamedKeys was set, for the start-up refusals that name it.
void note_origins(const detail::ConfigTree& tree, const std::string& path, DaemonConfig& c) {
    const YAML::Node& root = tree.root;  // const: a lookup must not insert the key
    for (const char* key : kNamedKeys) {
        const std::string k(key);
        const auto dot = k.find('.');
        const YAML::Node sec = root.IsMap() ? root[k.substr(0, dot)] : YAML::Node();
        const YAML::Node n = sec && sec.IsMap() ? sec[k.substr(dot + 1)] : YAML::Node();
        if (!n || n.IsNull()) continue;
        const YAML::Mark m = n.Mark();
        if (m.is_null() || m.line < 0) {
            c.origins[k] = "--set";  // command-line values carry no marks (reader.cpp)
            continue;
        }
        const std::string& file = tree.origins ? tree.origins->file_of(k) : path;
        c.origins[k] = file + ":" + std::to_string(m.line + 1);
    }
}

DaemonConfig load(const std::string& path, const std::vector<Override>& sets) {
    DaemonConfig c;
    c.file = path;
    detail::ConfigTree tree = detail::load_config_tree(path);
    c.files = tree.files;
    detail::apply_overrides(tree.root, sets);
    Reader top(tree.root, path, "", tree.origins);
    read_daq(top, c);
    read_loop_and_model(top, c);
    read_gains_and_estimator(top, c);
    read_supervisor(top, c.supervisor);
    read_service(top, c);
    read_metrics_section(top, c);
    read_web(top, c);
    top.finish();
    note_origins(tree, path, c);
    // What a recording keeps: the config in force, in one piece; gains_file as resolved,
    // since the text no longer sits next to the file it was relative to.
    if (!c.gains_file.empty()) tree.root["gains_file"] = c.gains_file;
    if (!c.sim.plant_file.empty()) tree.root["sim"]["plant_file"] = c.sim.plant_file;
    c.text = detail::emit_yaml(tree.root);
    return c;
}

}  // namespace

DaemonConfig load_daemon_config(const std::string& path, const std::vector<Override>& sets) {
    return detail::guarded_load(path, [&] { return load(path, sets); });
}

std::string key_origin(const DaemonConfig& cfg, const std::string& key) {
    const auto it = cfg.origins.find(key);
    if (it == cfg.origins.end())
        return key + " (the default; not set in " + cfg.file + (cfg.files.size() > 1 ? " or what it extends)" : ")");
    if (it->second == "--set") return "(--set) " + key;
    return it->second + ": " + key;
}

control::Gains reload_gains(const DaemonConfig& cfg) {
    if (!cfg.gains_file.empty()) return load_gains_file(cfg.gains_file);
    return load_daemon_config(cfg.file).gains;
}

control::Gains apply_gain_overrides(const control::Gains& base, const std::vector<Override>& kv) {
    return detail::guarded_load("(request)", [&] {
        // Start from the gains in force, expressed as a YAML tree, so one schema judges both.
        YAML::Node root = detail::gains_tree(base);
        detail::apply_overrides(root, kv);
        Reader r(root, "(request)", "");
        control::Gains g = base;
        detail::read_gains(r, g);
        r.finish();
        return g;
    });
}

}  // namespace suspd::config
