// Fault names for the config files, and the sanity check of a fault script against a map.
#include "suspd/drivers/sim_faults.hpp"

#include <cmath>
#include <cstring>

namespace suspd::drivers {
namespace {

struct KindName {
    Fault::Kind kind;
    const char* name;
};
constexpr KindName kKinds[] = {
    {Fault::Kind::Stuck, "stuck"},           {Fault::Kind::NanCode, "nan_code"},
    {Fault::Kind::OutOfRange, "out_of_range"}, {Fault::Kind::ReadError, "read_error"},
    {Fault::Kind::CounterJump, "counter_jump"}, {Fault::Kind::CounterWrap, "counter_wrap"},
    {Fault::Kind::NoiseBurst, "noise_burst"}, {Fault::Kind::ValveStuck, "valve_stuck"},
    {Fault::Kind::LateTick, "late_tick"},     {Fault::Kind::Crash, "crash"},
    {Fault::Kind::ServoStall, "servo_stall"},
};

}  // namespace

bool parse_fault_kind(const char* s, Fault::Kind& out) noexcept {
    if (s == nullptr) return false;
    for (const KindName& k : kKinds)
        if (std::strcmp(s, k.name) == 0) {
            out = k.kind;
            return true;
        }
    return false;
}

const char* to_string(Fault::Kind k) noexcept {
    for (const KindName& n : kKinds)
        if (n.kind == k) return n.name;
    return "unknown";
}

bool parse_signal(const char* s, Signal& out) noexcept {
    if (s == nullptr) return false;
    for (Signal sig : {Signal::Chassis, Signal::Wheel, Signal::Road, Signal::Accel})
        if (std::strcmp(s, to_string(sig)) == 0) {
            out = sig;
            return true;
        }
    return false;
}

bool fault_uses_signal(Fault::Kind k) noexcept {
    switch (k) {
        case Fault::Kind::ReadError:
        case Fault::Kind::ValveStuck:
        case Fault::Kind::LateTick:
        case Fault::Kind::ServoStall:
        case Fault::Kind::Crash: return false;
        default: return true;
    }
}

std::string check_faults(const std::vector<Fault>& faults, const ChannelMap& map, std::uint32_t adc_maxdata) {
    for (std::size_t i = 0; i < faults.size(); ++i) {
        const Fault& f = faults[i];
        const std::string who = "fault " + std::to_string(i) + " (" + to_string(f.kind) + ")";
        if (!(std::isfinite(f.start) && f.start >= 0.0))
            return who + ": start must be a time >= 0 s";
        if (!(std::isfinite(f.duration) && f.duration >= 0.0))
            return who + ": duration must be a time >= 0 s";
        if (!std::isfinite(f.magnitude)) return who + ": magnitude must be finite";
        const bool is_counter = f.signal != Signal::Accel &&
                                position_channel(map, f.signal)->kind == PositionChannel::Kind::Counter;
        const std::string sig = to_string(f.signal);
        switch (f.kind) {
            case Fault::Kind::CounterJump:
                if (!is_counter) return who + ": needs a counter signal, but " + sig + " is analog";
                if (std::fabs(f.magnitude) > 2147483647.0)
                    return who + ": magnitude must be a count below 2^31 in size";
                break;
            case Fault::Kind::CounterWrap:
                if (!is_counter) return who + ": needs a counter signal, but " + sig + " is analog";
                if (f.magnitude != 0.0 && f.magnitude != 31.0 && f.magnitude != 32.0)
                    return who + ": magnitude selects the boundary: 31 (2^31) or 32 (2^32, also 0)";
                break;
            case Fault::Kind::NanCode:
                if (is_counter) return who + ": needs an analog signal, but " + sig + " is read by a counter";
                if (adc_maxdata == 0xFFFFFFFFu)
                    return who + ": a 32-bit converter has no code above maxdata; use a 16-bit ADC";
                break;
            case Fault::Kind::NoiseBurst:
                if (f.magnitude < 0.0) return who + ": magnitude is an RMS, it must be >= 0";
                break;
            case Fault::Kind::ServoStall:
                if (!map.road_servo.enabled) return who + ": needs a road servo (channels.road_servo.enabled)";
                break;
            case Fault::Kind::LateTick:
                if (f.magnitude < 0.0 || f.magnitude > 10.0)
                    return who + ": magnitude is a delay in seconds, 0..10";
                break;
            default: break;
        }
    }
    return {};
}

}  // namespace suspd::drivers
