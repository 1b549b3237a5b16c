// The channel map's schema (`channels:` of a daemon config) and the bench's default wiring.
#include <cmath>
#include <cstdio>
#include <string>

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

std::string volts(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

// The road plate's servo drive on a second AO channel (the paper's Section 5).
void read_road_servo(Reader& r, const drivers::ValveChannel& valve, drivers::RoadServoChannel& s) {
    s.enabled = r.boolean("enabled", s.enabled);
    s.channel = static_cast<int>(r.integer("channel", s.channel, 0, 3));  // the 6229's AO 0-3
    s.range = static_cast<int>(r.integer("range", s.range, 0, 15));
    s.volts_per_m = r.number("volts_per_m", s.volts_per_m, Range::any(), "V/m");
    if (s.volts_per_m == 0.0) r.fail("volts_per_m", "must not be 0 (its sign is the drive's direction)");
    s.offset_v = r.number("offset", s.offset_v, Range::closed(-10, 10), "V");
    s.stroke_m = r.number("stroke", s.stroke_m, Range::above(0), "m");
    s.max_velocity = r.number("max_velocity", s.max_velocity, Range::above(0), "m/s");
    s.max_acceleration = r.number("max_acceleration", s.max_acceleration, Range::above(0), "m/s^2");
    s.ramp_s = r.number("ramp", s.ramp_s, Range::at_least(0), "s");
    s.max_following_error = r.number("max_following_error", s.max_following_error, Range::above(0), "m");
    s.following_error_s = r.number("following_error_s", s.following_error_s, Range::at_least(0), "s (0: never)");
    s.lag_s = r.number("lag_s", s.lag_s, Range::closed(0, 1), "s");
    // The command at either end of the stroke must be a voltage the AO channel (+-10 V) has:
    // a clipped command would stop the plate short of where the limiter believes it is.
    const double span = std::abs(s.offset_v) + std::abs(s.volts_per_m) * s.stroke_m;
    if (span > 10.0)
        r.fail("stroke", "|offset| + |volts_per_m| * stroke = " + volts(span) +
                             " V exceeds the AO channel's 10 V: lower volts_per_m, stroke or offset");
    // Only a wired servo owns its channel; a disabled section is never written.
    if (s.enabled && s.channel == valve.channel)
        r.fail("channel", "AO " + std::to_string(s.channel) +
                              " is the valve's (channels.valve.channel): the road servo needs its own AO channel");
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
    Reader rs = r.section("road_servo");
    read_road_servo(rs, m.valve, m.road_servo);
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
    // The road servo's numbers as bench.yaml writes them, but disabled: a config must say
    // `enabled: true` before the daemon moves a plate (the VM rigs use AO 1 for a sensor).
    m.road_servo = {.enabled = false, .channel = 1, .range = 0, .volts_per_m = 100.0, .offset_v = 0.0,
                    .stroke_m = 0.04, .max_velocity = 0.2, .max_acceleration = 3.0, .ramp_s = 2.0,
                    .max_following_error = 0.005, .following_error_s = 0.1, .lag_s = 0.025};
}

}  // namespace suspd::config::detail
