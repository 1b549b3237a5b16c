// The channel map's schema (`channels:` of a daemon config) and the bench's default wiring.
#include "schema.hpp"

namespace suspd::config::detail {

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

}  // namespace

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

void bench_wiring_defaults(drivers::ChannelMap& m) {
    // The bench's wiring, as config/bench.yaml writes it (COMEDI.md: NI's usual counter
    // pins; the road encoder as a voltage on AI 0, the accelerometer at 1 V/g on AI 1;
    // test_daemon_config_extends checks the two agree). The safe voltage defaults to the
    // bias: the spring keeps its equilibrium pressure (passive).
    m.chassis.kind = drivers::PositionChannel::Kind::Counter;
    m.chassis.counter = {0, 8, 10, -1, 1.0e-5, 1};
    m.wheel.kind = drivers::PositionChannel::Kind::Counter;
    m.wheel.counter = {1, 3, 11, -1, 1.0e-5, 1};
    m.road.kind = drivers::PositionChannel::Kind::Analog;
    m.road.analog = {0, 0, drivers::Aref::Diff, 0.01, 0.0};
    m.accel = {1, 0, drivers::Aref::Diff, 1.0 / 0.10194, 0.0};  // sensitivity 0.10194 V/(m/s^2)
    m.valve.safe_v = m.valve.bias_v;
}

}  // namespace suspd::config::detail
