// Which signal sits in which AI slot: one layout shared by every backend and by Units.
#pragma once

#include "suspd/drivers/channel_map.hpp"
#include "suspd/drivers/daq.hpp"

namespace suspd::drivers {

using Signal = AiSlots::Signal;

// "chassis", "wheel", "road", "accel".
const char* to_string(Signal s) noexcept;

// The position channel of chassis/wheel/road (nullptr for Accel).
const PositionChannel* position_channel(const ChannelMap& m, Signal s) noexcept;

// The analog input behind a signal, or nullptr when it is read by a counter.
const AnalogInput* analog_input(const ChannelMap& m, Signal s) noexcept;

// The slot layout for a map: analog positions in the order chassis, wheel, road, then
// the accelerometer; identity polynomials (the backend fills in its calibration).
// The map must have passed check_channel_map (at most RawInputs::kMaxAi slots).
AiSlots make_ai_slots(const ChannelMap& m) noexcept;

// The AI slot holding a signal, or -1.
int slot_of(const AiSlots& slots, Signal s) noexcept;

}  // namespace suspd::drivers
