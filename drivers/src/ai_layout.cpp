#include "suspd/drivers/ai_layout.hpp"

namespace suspd::drivers {

const char* to_string(Signal s) noexcept {
    switch (s) {
        case Signal::Chassis: return "chassis";
        case Signal::Wheel: return "wheel";
        case Signal::Road: return "road";
        case Signal::Accel: return "accel";
    }
    return "unknown";
}

const PositionChannel* position_channel(const ChannelMap& m, Signal s) noexcept {
    switch (s) {
        case Signal::Chassis: return &m.chassis;
        case Signal::Wheel: return &m.wheel;
        case Signal::Road: return &m.road;
        case Signal::Accel: return nullptr;
    }
    return nullptr;
}

const AnalogInput* analog_input(const ChannelMap& m, Signal s) noexcept {
    if (s == Signal::Accel) return &m.accel;
    const PositionChannel* p = position_channel(m, s);
    return (p != nullptr && p->kind == PositionChannel::Kind::Analog) ? &p->analog : nullptr;
}

AiSlots make_ai_slots(const ChannelMap& m) noexcept {
    AiSlots slots{};
    for (Signal s : {Signal::Chassis, Signal::Wheel, Signal::Road, Signal::Accel}) {
        if (analog_input(m, s) == nullptr || slots.count >= RawInputs::kMaxAi) continue;
        slots.signal[static_cast<std::size_t>(slots.count)] = s;
        slots.to_volts[static_cast<std::size_t>(slots.count)] = Poly{};
        ++slots.count;
    }
    return slots;
}

int slot_of(const AiSlots& slots, Signal s) noexcept {
    for (int i = 0; i < slots.count && i < RawInputs::kMaxAi; ++i)
        if (slots.signal[static_cast<std::size_t>(i)] == s) return i;
    return -1;
}

}  // namespace suspd::drivers
