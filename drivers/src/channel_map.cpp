// check_channel_map: refuse a map the card cannot serve, with a reason that says what to change.
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "suspd/drivers/ai_layout.hpp"
#include "suspd/drivers/channel_map.hpp"

namespace suspd::drivers {
namespace {

constexpr int kPfiPins = 16;  // PFI 0-15 can be routed to a counter's A/B/Z

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}
std::string num(int v) { return std::to_string(v); }

// A position's counter: number, pins, scale, direction.
std::string check_counter(const char* name, const CounterInput& c, int counters) {
    const std::string who = std::string(name) + " position";
    if (c.counter < 0 || c.counter >= counters)
        return who + ": counter " + num(c.counter) + " does not exist (the card has counters 0.." +
               num(counters - 1) + ")";
    if (c.pfi_z >= 0)
        return who + ": pfi_z " + num(c.pfi_z) + " wires an index (Z) input, which reloads the count on every "
               "index pulse; a multi-turn cable-encoder drum fires Z once per turn, so the position would jump "
               "back every turn: set pfi_z to -1 (no index)";
    if (c.pfi_z != -1) return who + ": pfi_z " + num(c.pfi_z) + " is not -1 (no index)";
    const std::array<std::pair<const char*, int>, 2> pins{{{"A", c.pfi_a}, {"B", c.pfi_b}}};
    for (const auto& [phase, pin] : pins) {
        if (pin < 0 || pin >= kPfiPins)
            return who + ": PFI" + num(pin) + " for phase " + phase + " does not exist (PFI 0.." +
                   num(kPfiPins - 1) + ")";
    }
    if (c.pfi_a == c.pfi_b)
        return who + ": phases A and B need distinct PFI pins (got A=PFI" + num(c.pfi_a) + ", B=PFI" +
               num(c.pfi_b) + ")";
    if (!(std::isfinite(c.m_per_count) && c.m_per_count > 0.0))
        return who + ": m_per_count must be a positive number of metres per count (got " +
               num(c.m_per_count) + ")";
    if (c.direction != 1 && c.direction != -1)
        return who + ": direction must be +1 or -1 (got " + num(c.direction) + ")";
    return {};
}

std::string check_analog(const char* name, const AnalogInput& a, int ai_channels) {
    const std::string who = std::string(name) + (std::string(name) == "accel" ? "" : " position");
    if (a.channel < 0 || a.channel >= ai_channels)
        return who + ": AI channel " + num(a.channel) + " does not exist (the card has AI 0.." +
               num(ai_channels - 1) + ")";
    if (a.range < 0) return who + ": AI range " + num(a.range) + " is not a range index (0 = +-10 V)";
    if (a.aref == Aref::Other)
        return who + ": aref 'other' (AREF_OTHER) selects the card's internal calibration source on M-series "
               "boards, not the AI pin: use diff, ground or common";
    if (a.aref == Aref::Diff) {
        // M-series: AI n pairs with AI n+8 within each bank of 16 (COMEDI.md).
        if (a.channel % 16 >= 8 || a.channel + 8 >= ai_channels)
            return who + ": AI channel " + num(a.channel) +
                   " cannot be differential (the pairs are AI n with AI n+8, n = 0-7 in each bank of 16)";
    }
    if (!(std::isfinite(a.gain) && a.gain != 0.0))
        return who + ": gain must be a finite, non-zero number of units per volt (got " + num(a.gain) + ")";
    if (!std::isfinite(a.offset)) return who + ": offset must be finite";
    return {};
}

// The road servo's AO channel, scale and limits (only when it is wired).
std::string check_road_servo(const RoadServoChannel& r, const ValveChannel& v, int ao_channels) {
    constexpr double kAoVolts = 10.0;  // the 6229's AO range: +-10 V
    const std::string who = "road_servo: ";
    if (r.channel < 0 || r.channel >= ao_channels)
        return who + "AO channel " + num(r.channel) + " does not exist (the card has AO 0.." + num(ao_channels - 1) +
               ")";
    if (r.channel == v.channel)
        return who + "AO channel " + num(r.channel) + " is the valve's: the servo needs an AO channel of its own "
               "(the 6229's second, AO 1)";
    if (r.range < 0) return who + "AO range " + num(r.range) + " is not a range index (0 = +-10 V)";
    if (!(std::isfinite(r.volts_per_m) && r.volts_per_m != 0.0))
        return who + "volts_per_m must be a finite, non-zero number of volts per metre of commanded position (got " +
               num(r.volts_per_m) + ")";
    if (!std::isfinite(r.offset_v))
        return who + "offset_v must be a finite voltage (the drive's input at the rest position; got " +
               num(r.offset_v) + ")";
    if (!(std::isfinite(r.stroke_m) && r.stroke_m > 0.0))
        return who + "stroke_m must be a positive number of metres (the plate's travel from rest; got " +
               num(r.stroke_m) + ")";
    const double reach = std::fabs(r.offset_v) + std::fabs(r.volts_per_m) * r.stroke_m;
    if (!(reach <= kAoVolts))
        return who + "the full stroke needs |offset_v| + |volts_per_m| * stroke_m = " + num(reach) +
               " V, beyond the AO's +-10 V: lower volts_per_m or stroke_m, or bring offset_v towards 0";
    if (!(std::isfinite(r.max_velocity) && r.max_velocity > 0.0))
        return who + "max_velocity must be a positive number of m/s (got " + num(r.max_velocity) + ")";
    if (!(std::isfinite(r.max_acceleration) && r.max_acceleration > 0.0))
        return who + "max_acceleration must be a positive number of m/s^2 (got " + num(r.max_acceleration) + ")";
    if (!(std::isfinite(r.ramp_s) && r.ramp_s >= 0.0))
        return who + "ramp_s must be a number of seconds >= 0 (got " + num(r.ramp_s) + ")";
    if (!(std::isfinite(r.max_following_error) && r.max_following_error > 0.0))
        return who + "max_following_error must be a positive number of metres (got " + num(r.max_following_error) +
               ")";
    if (!(std::isfinite(r.lag_s) && r.lag_s >= 0.0))
        return who + "lag_s must be a number of seconds >= 0 (got " + num(r.lag_s) + ")";
    if (!(std::isfinite(r.following_error_s) && r.following_error_s >= 0.0))
        return who + "following_error_s must be a number of seconds >= 0 (0: never a fault; got " +
               num(r.following_error_s) + ")";
    return {};
}

}  // namespace

std::string check_channel_map(const ChannelMap& m, int counters, int ai_channels) {
    return check_channel_map(m, counters, ai_channels, 4);
}

std::string check_channel_map(const ChannelMap& m, int counters, int ai_channels, int ao_channels) {
    const std::array<Signal, 3> positions{Signal::Chassis, Signal::Wheel, Signal::Road};

    // Counters: at most `counters` of them, each used once, pins not shared.
    int n_counter = 0;
    std::array<const char*, 2> counter_owner{nullptr, nullptr};
    std::array<const char*, kPfiPins> pin_owner{};
    for (Signal s : positions) {
        const PositionChannel& p = *position_channel(m, s);
        if (p.kind != PositionChannel::Kind::Counter) continue;
        ++n_counter;
        if (n_counter > counters)
            return std::string(to_string(s)) + " position needs counter number " + num(n_counter) +
                   ", but the card has only " + num(counters) + (counters == 1 ? " counter" : " counters") +
                   ": read it as an analog signal (kind: analog) instead";
        if (std::string r = check_counter(to_string(s), p.counter, counters); !r.empty()) return r;
        const auto k = static_cast<std::size_t>(p.counter.counter);
        if (k < counter_owner.size()) {
            if (counter_owner[k] != nullptr)
                return std::string(to_string(s)) + " position: counter " + num(p.counter.counter) +
                       " is already used by the " + counter_owner[k] + " position (duplicate counter)";
            counter_owner[k] = to_string(s);
        }
        for (int pin : {p.counter.pfi_a, p.counter.pfi_b}) {
            const auto u = static_cast<std::size_t>(pin);
            if (pin_owner[u] != nullptr)
                return std::string(to_string(s)) + " position: PFI" + num(pin) +
                       " is already wired to the " + pin_owner[u] + " encoder (duplicate PFI pin)";
            pin_owner[u] = to_string(s);
        }
    }

    // Analog inputs: positions read as voltages, and the accelerometer.
    int n_ai = 0;
    std::array<const char*, 64> ai_owner{};  // covers any plausible card; larger channels fail below
    for (Signal s : {Signal::Chassis, Signal::Wheel, Signal::Road, Signal::Accel}) {
        const AnalogInput* a = analog_input(m, s);
        if (a == nullptr) continue;
        ++n_ai;
        if (n_ai > RawInputs::kMaxAi)
            return "too many analog signals: " + num(n_ai) + " > " + num(RawInputs::kMaxAi);
        if (std::string r = check_analog(to_string(s), *a, ai_channels); !r.empty()) return r;
        const std::string who = std::string(to_string(s)) + (s == Signal::Accel ? "" : " position");
        for (int ch : {a->channel, a->aref == Aref::Diff ? a->channel + 8 : -1}) {
            if (ch < 0) continue;
            if (ch >= static_cast<int>(ai_owner.size()))
                return who + ": AI channel " + num(ch) + " is beyond what suspd supports (AI 0..63)";
            const auto u = static_cast<std::size_t>(ch);
            if (ai_owner[u] != nullptr)
                return who + ": AI channel " + num(ch) + (ch == a->channel ? "" : " (its differential pair)") +
                       " is already used by the " + ai_owner[u] + " signal (duplicate AI channel)";
            ai_owner[u] = to_string(s);
        }
    }

    // The valve.
    const ValveChannel& v = m.valve;
    if (v.channel < 0 || v.channel >= ao_channels)
        return "valve: AO channel " + num(v.channel) + " does not exist (the card has AO 0.." +
               num(ao_channels - 1) + ")";
    if (v.range < 0) return "valve: AO range " + num(v.range) + " is not a range index";
    if (!(std::isfinite(v.v_min) && std::isfinite(v.v_max) && v.v_min < v.v_max))
        return "valve: the range [" + num(v.v_min) + ", " + num(v.v_max) + "] V is empty or not finite";
    if (!(std::isfinite(v.safe_v) && v.safe_v >= v.v_min && v.safe_v <= v.v_max))
        return "valve: safe voltage " + num(v.safe_v) + " V is outside the valve range [" + num(v.v_min) +
               ", " + num(v.v_max) + "] V";
    if (!(std::isfinite(v.bias_v) && v.bias_v >= v.v_min && v.bias_v <= v.v_max))
        return "valve: bias voltage " + num(v.bias_v) + " V is outside the valve range [" + num(v.v_min) +
               ", " + num(v.v_max) + "] V";
    if (!(std::isfinite(v.slew_v_per_s) && v.slew_v_per_s >= 0.0))
        return "valve: slew limit " + num(v.slew_v_per_s) + " V/s must be >= 0 (0: none)";

    if (m.road_servo.enabled)
        if (std::string r = check_road_servo(m.road_servo, v, ao_channels); !r.empty()) return r;

    if (m.zero_samples < 1)
        return "zero_samples must be at least 1 (got " + num(m.zero_samples) + ")";
    return {};
}

}  // namespace suspd::drivers
