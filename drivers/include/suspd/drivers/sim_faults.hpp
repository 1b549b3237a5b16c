// Scriptable faults of the simulated DAQ: what goes wrong, on which signal, when (sim time).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "suspd/drivers/ai_layout.hpp"
#include "suspd/drivers/channel_map.hpp"

namespace suspd::drivers {

struct Fault {
    enum class Kind : std::uint8_t {
        Stuck,        // the signal repeats its last raw value
        NanCode,      // an analog signal reads a code above maxdata (Units: NaN)
        OutOfRange,   // analog: the rail code (maxdata); counter: a jump of 2^30 counts
        ReadError,    // read() returns ReadError
        CounterJump,  // the counter gains `magnitude` counts once, at `start` (and keeps them)
        CounterWrap,  // the counter's register starts on a wrap boundary (see below)
        NoiseBurst,   // Gaussian noise of RMS `magnitude` (engineering units) is added
        ValveStuck,   // the valve ignores writes: the plant keeps the last value
        LateTick,     // read() sleeps `magnitude` seconds, once
        Crash,        // read() raises SIGSEGV on the loop thread, once: proves the fatal-signal path
        ServoStall,   // the road servo's drive stalls (unpowered, jammed): the plate stops where it is
    };
    Kind kind = Kind::Stuck;
    Signal signal = Signal::Chassis;  // for Stuck, NanCode, OutOfRange, Counter*, NoiseBurst
    double start = 0.0;               // s of sim time
    double duration = 0.0;            // s; the fault is active on [start, start + duration)
    // CounterJump: counts; NoiseBurst: RMS in m or m/s^2; LateTick: seconds of delay;
    // CounterWrap: the boundary, 31 (2^31, where the register read as int32 flips sign) or
    // 32 (2^32, where it wraps to 0; 0 means 32). The register's initial value is set so that
    // the signal's rest position (where the plant starts) sits exactly on the boundary: it
    // crosses it each time the position passes through rest, which any moving road makes
    // happen inside a window longer than half its period. CounterWrap acts from open() on:
    // start/duration only document when the crossing is expected (the closed loop decides
    // where the position is, so an exact crossing time cannot be scripted).
    double magnitude = 0.0;

    bool active(double t) const noexcept { return t >= start && t < start + duration; }
};

// Names used by the config files: stuck, nan_code, out_of_range, read_error, counter_jump,
// counter_wrap, noise_burst, valve_stuck, late_tick, crash, servo_stall.
bool parse_fault_kind(const char* s, Fault::Kind& out) noexcept;
const char* to_string(Fault::Kind k) noexcept;
// chassis, wheel, road, accel.
bool parse_signal(const char* s, Signal& out) noexcept;
// Whether the kind acts on Fault::signal.
bool fault_uses_signal(Fault::Kind k) noexcept;

// Empty when every fault makes sense for the map (times finite and >= 0, a counter fault on
// a counter signal, NanCode on an analog one, magnitudes in range, ...), else the reason,
// naming the fault by its index and kind. `adc_maxdata` is the analog converter's top code
// (NanCode needs a code above it).
std::string check_faults(const std::vector<Fault>& faults, const ChannelMap& map,
                         std::uint32_t adc_maxdata = 65535);

}  // namespace suspd::drivers
