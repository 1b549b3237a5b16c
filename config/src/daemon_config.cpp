#include "suspd/config/daemon_config.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "schema.hpp"

namespace suspd::config {

using detail::Range;
using detail::Reader;

namespace {

drivers::Aref read_aref(Reader& r, drivers::Aref def) {
    const char* names[] = {"ground", "common", "diff", "other"};
    const std::string s = r.choice("aref", names[static_cast<int>(def)], {"ground", "common", "diff", "other"});
    for (int i = 0; i < 4; ++i)
        if (s == names[i]) return static_cast<drivers::Aref>(i);
    return def;
}

void read_analog(Reader& r, drivers::AnalogInput& a, const char* gain_key, const char* unit) {
    a.channel = static_cast<int>(r.integer("channel", a.channel, 0, 31));
    a.range = static_cast<int>(r.integer("range", a.range, 0, 15));
    a.aref = read_aref(r, a.aref);
    if (gain_key != nullptr) {
        a.gain = r.number(gain_key, a.gain, Range::any(), unit);
        if (a.gain == 0.0) r.fail(gain_key, "must not be 0");
    }
    a.offset = r.number("offset", a.offset, Range::any(), "");
}

void read_position(Reader& r, drivers::PositionChannel& p) {
    const bool counter = r.choice("type", p.kind == drivers::PositionChannel::Kind::Counter ? "counter" : "analog",
                                  {"counter", "analog"}) == "counter";
    p.kind = counter ? drivers::PositionChannel::Kind::Counter : drivers::PositionChannel::Kind::Analog;
    if (counter) {
        auto& c = p.counter;
        c.counter = static_cast<int>(r.integer("counter", c.counter, 0, 1));  // the 6229 has two
        c.pfi_a = static_cast<int>(r.integer("pfi_a", c.pfi_a, 0, 15));
        c.pfi_b = static_cast<int>(r.integer("pfi_b", c.pfi_b, 0, 15));
        c.pfi_z = static_cast<int>(r.integer("pfi_z", c.pfi_z, -1, 15));
        c.m_per_count = r.number("m_per_count", c.m_per_count, Range::above(0), "m/count");
        c.direction = static_cast<int>(r.integer("direction", c.direction, -1, 1));
        if (c.direction == 0) r.fail("direction", "must be +1 or -1");
    } else {
        read_analog(r, p.analog, "m_per_volt", "m/V");
    }
    r.finish();
}

void read_channels(Reader& r, drivers::ChannelMap& m) {
    Reader ch = r.section("chassis");
    read_position(ch, m.chassis);
    Reader wh = r.section("wheel");
    read_position(wh, m.wheel);
    Reader rd = r.section("road");
    read_position(rd, m.road);
    Reader ac = r.section("accel");
    // The 352C03 (about 10 mV/g) times the conditioner's gain, in V/(m/s^2).
    const double sens = ac.number("sensitivity", 1.0 / m.accel.gain, Range::above(0), "V/(m/s^2)");
    read_analog(ac, m.accel, nullptr, nullptr);
    m.accel.gain = 1.0 / sens;
    ac.finish();
    Reader v = r.section("valve");
    auto& va = m.valve;
    // The board's own channel count is checked when the device opens (comedi_setup).
    va.channel = static_cast<int>(v.integer("channel", va.channel, 0, 31));
    va.range = static_cast<int>(v.integer("range", va.range, 0, 15));
    va.v_min = v.number("v_min", va.v_min, Range::closed(-10, 10), "V");
    va.v_max = v.number("v_max", va.v_max, Range::closed(-10, 10), "V");
    if (va.v_max <= va.v_min) v.fail("v_max", "must be above v_min");
    const Range inside = Range::closed(va.v_min, va.v_max);
    va.bias_v = v.number("bias", va.bias_v, inside, "V");
    va.safe_v = v.number("safe", va.safe_v, inside, "V");
    va.slew_v_per_s = v.number("slew", va.slew_v_per_s, Range::at_least(0), "V/s");
    v.finish();
    m.zero_samples = static_cast<int>(r.integer("zero_samples", m.zero_samples, 0, 100000));
    r.finish();
}

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

DaemonConfig load_daemon_config(const std::string& path, const std::vector<Override>& sets) {
    DaemonConfig c;
    c.file = path;
    YAML::Node root = detail::load_file(path);
    c.text = slurp(path);
    if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    detail::apply_overrides(root, sets);
    Reader top(root, path, "");

    Reader daq = top.section("daq");
    c.backend = daq.choice("backend", c.backend, {"comedi", "sim"});
    c.channels.device = daq.string("device", c.channels.device);
    c.channels.board = daq.string("board", c.channels.board);
    c.channels.calibration_file = daq.string("calibration_file", c.channels.calibration_file);
    daq.finish();

    // Defaults are the bench's wiring (COMEDI.md: NI's usual counter pins; the road
    // encoder as a voltage on AI 0, the accelerometer at 1 V/g on AI 1). The safe voltage
    // defaults to the bias: the spring keeps its equilibrium pressure (passive).
    c.channels.chassis.kind = drivers::PositionChannel::Kind::Counter;
    c.channels.chassis.counter = {0, 8, 10, -1, 1.0e-5, 1};
    c.channels.wheel.kind = drivers::PositionChannel::Kind::Counter;
    c.channels.wheel.counter = {1, 3, 11, -1, 1.0e-5, 1};
    c.channels.road.kind = drivers::PositionChannel::Kind::Analog;
    c.channels.road.analog = {0, 0, drivers::Aref::Diff, 0.01, 0.0};
    c.channels.accel = {1, 0, drivers::Aref::Diff, 9.81, 0.0};
    c.channels.valve.safe_v = c.channels.valve.bias_v;
    Reader ch = top.section("channels");
    read_channels(ch, c.channels);
    // Board-independent checks here (two counters: the 6229's, and so the bench's);
    // channel counts of the actual board are checked when the device opens.
    const std::string why = drivers::check_channel_map(c.channels, 2, 32, 32);
    if (!why.empty()) ch.fail("", why);

    Reader loop = top.section("loop");
    c.loop.rate_hz = loop.number("rate", c.loop.rate_hz, Range::closed(10, 20000), "Hz");
    c.loop.priority = static_cast<int>(loop.integer("priority", c.loop.priority, 1, 99));
    c.loop.cpu = static_cast<int>(loop.integer("cpu", c.loop.cpu, -1, 1023));
    c.loop.controller = loop.choice("controller", c.loop.controller, {"passive", "smc", "smc-ndob"});
    c.loop.prefault_stack_kib = static_cast<int>(loop.integer("prefault_stack_kib", c.loop.prefault_stack_kib, 0, 65536));
    c.loop.prefault_heap_kib = static_cast<int>(loop.integer("prefault_heap_kib", c.loop.prefault_heap_kib, 0, 1 << 20));
    loop.finish();

    Reader model = top.section("model");
    c.model.ms0 = model.number("ms0", c.model.ms0, Range::above(0), "kg");
    c.model.ks = model.number("ks", c.model.ks, Range::at_least(0), "N/m");
    c.model.Aas = model.number("Aas", c.model.Aas, Range::above(0), "m^2");
    c.model.kin = model.number("kin", c.model.kin, Range::above(0), "Pa/V");
    model.finish();

    c.gains_file = top.string("gains_file", "");
    if (!c.gains_file.empty()) {
        std::filesystem::path g(c.gains_file);
        if (g.is_relative()) c.gains_file = (std::filesystem::path(path).parent_path() / g).string();
        if (top.has("gains")) top.fail("gains", "give either gains_file or gains, not both");
        c.gains = load_gains_file(c.gains_file);
    }
    Reader gains = top.section("gains");
    detail::read_gains(gains, c.gains);
    gains.finish();

    Reader est = top.section("estimator");
    detail::read_estimator(est, c.estimator);
    est.finish();

    Reader sup = top.section("supervisor");
    auto& s = c.supervisor;
    s.enabled = sup.boolean("enabled", s.enabled);
    s.rattle_space = sup.number("rattle_space", s.rattle_space, Range::above(0), "m");
    s.deflection_frac = sup.number("deflection_frac", s.deflection_frac, Range::closed(0.05, 2.0), "of rattle_space");
    s.acc_limit = sup.number("acc_limit", s.acc_limit, Range::above(0), "m/s^2");
    s.position_limit = sup.number("position_limit", s.position_limit, Range::above(0), "m");
    s.stuck_ticks = static_cast<int>(sup.integer("stuck_ticks", s.stuck_ticks, 0, 1000000));
    s.max_consecutive_overruns =
        static_cast<int>(sup.integer("max_consecutive_overruns", s.max_consecutive_overruns, 1, 1000000));
    s.max_saturated_ticks = static_cast<int>(sup.integer("max_saturated_ticks", s.max_saturated_ticks, 0, 100000000));
    s.max_daq_errors = static_cast<int>(sup.integer("max_daq_errors", s.max_daq_errors, 1, 1000));
    sup.finish();

    Reader sock = top.section("socket");
    c.socket.path = sock.string("path", c.socket.path);
    c.socket.group = sock.string("group", c.socket.group);
    sock.finish();

    Reader rec = top.section("recording");
    c.recording.dir = rec.string("dir", c.recording.dir);
    c.recording.queue_ticks = static_cast<int>(rec.integer("queue_ticks", c.recording.queue_ticks, 1024, 1 << 24));
    if ((c.recording.queue_ticks & (c.recording.queue_ticks - 1)) != 0)
        rec.fail("queue_ticks", "must be a power of two");
    c.recording.block_ticks = static_cast<int>(rec.integer("block_ticks", c.recording.block_ticks, 1, 65536));
    rec.finish();

    Reader simr = top.section("sim");
    c.sim.scenario = simr.string("scenario", c.sim.scenario);
    c.sim.repeat = simr.boolean("repeat", c.sim.repeat);
    simr.finish();

    top.finish();
    return c;
}

control::Gains reload_gains(const DaemonConfig& cfg) {
    if (!cfg.gains_file.empty()) return load_gains_file(cfg.gains_file);
    return load_daemon_config(cfg.file).gains;
}

control::Gains apply_gain_overrides(const control::Gains& base, const std::vector<Override>& kv) {
    // Start from the gains in force, expressed as a YAML tree, so one schema judges both.
    YAML::Node root(YAML::NodeType::Map);
    root["lambda"] = base.lambda;
    root["eta"] = base.eta;
    root["v1"] = base.v1;
    root["v2"] = base.v2;
    root["switching"] = base.switching == control::SwitchingKind::Sign ? "sign" : "sat";
    root["phi"] = base.phi;
    root["d1dot_tau"] = base.d1dot_tau;
    root["adaptive"]["enabled"] = base.adaptive.enabled;
    root["adaptive"]["kappa"] = base.adaptive.kappa;
    root["adaptive"]["leakage"] = base.adaptive.leakage;
    root["adaptive"]["eta_min"] = base.adaptive.eta_min;
    root["adaptive"]["eta_max"] = base.adaptive.eta_max;
    detail::apply_overrides(root, kv);
    Reader r(root, "(request)", "");
    control::Gains g = base;
    detail::read_gains(r, g);
    r.finish();
    return g;
}

}  // namespace suspd::config
