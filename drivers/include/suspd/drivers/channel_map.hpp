// How the bench's sensors and valve are wired to the card (config/bench.yaml).
#pragma once
#include <string>

namespace suspd::drivers {

// Other (AREF_OTHER) selects the M-series' internal calibration source: check_channel_map refuses it.
enum class Aref { Ground, Common, Diff, Other };

// A position read by a quadrature encoder on one of the card's counters (X4).
struct CounterInput {
    int counter = 0;            // 0 or 1 (the 6229 has two)
    int pfi_a = 8, pfi_b = 10;  // PFI pins of the A/B phases
    int pfi_z = -1;             // index pin: must stay -1 (check_channel_map refuses an index,
                                // which would reload the count every drum turn)
    double m_per_count = 1.0e-5;
    int direction = 1;          // +1 or -1
};

// An analog input: engineering value = gain * volts + offset.
struct AnalogInput {
    int channel = 0;
    int range = 0;              // range index (0 = +-10 V on the 6229)
    Aref aref = Aref::Diff;
    double gain = 1.0;          // engineering units per volt
    double offset = 0.0;        // engineering units
};

struct PositionChannel {
    enum class Kind { Counter, Analog } kind = Kind::Counter;
    CounterInput counter{};
    AnalogInput analog{};
};

struct ValveChannel {
    int channel = 0;            // AO channel
    int range = 0;
    double v_min = 0.0, v_max = 10.0;  // V, the regulator's input range
    double safe_v = 0.0;        // V, written on every exit path
    double bias_v = 5.0;        // V, u0: the equilibrium voltage
    double slew_v_per_s = 0.0;  // V/s, 0 for none
};

// The road plate's servo drive (the paper's Section 5): the card's second AO channel
// commands the plate's position, the drive closes its own position loop. The daemon moves
// the plate only while it runs an experiment; every command is limited here (stroke,
// velocity, acceleration) before it reaches the card, and ramps in from and back to rest.
struct RoadServoChannel {
    bool enabled = false;            // false: no servo wired (the road is not commanded)
    int channel = 1;                 // AO channel (the 6229's second)
    int range = 0;                   // AO range index (0 = +-10 V)
    double volts_per_m = 100.0;      // V per metre of commanded position (the drive's input scale)
    double offset_v = 0.0;           // V at the rest position (0 m)
    double stroke_m = 0.04;          // m, |command| never exceeds this (the plate's travel from rest)
    double max_velocity = 0.2;       // m/s
    double max_acceleration = 3.0;   // m/s^2
    double ramp_s = 2.0;             // s, the blend from rest into a profile and back out
    double max_following_error = 0.005;  // m, |measured road - command| beyond this ...
    double following_error_s = 0.1;      // s, ... for this long is a FAULT (0: never)
    double lag_s = 0.025;                // s, the drive's lag behind a moving command: the
                                         // error allowed grows by lag_s * |command velocity|
};

struct ChannelMap {
    std::string device = "/dev/comedi0";
    std::string board = "pci-6229";
    std::string calibration_file;  // empty: comedilib's default path for the device
    // comedi_lock every subdevice used (AI, AO, counters, PFI) for as long as the device is
    // open. Only a loopback test rig whose second process must reach the same AI/AO
    // (comedi_test + tests/vm/bench_emulator) turns it off; open() then warns.
    bool lock_subdevices = true;
    PositionChannel chassis{}, wheel{}, road{};
    AnalogInput accel{};        // gain = 1 / (sensitivity in V/(m/s^2))
    ValveChannel valve{};
    RoadServoChannel road_servo{};
    int zero_samples = 500;     // samples averaged at rest before arming
};

// Returns an empty string when the map is usable on a card with `counters`
// counters and `ai_channels` analog inputs, else the reason (e.g. a third counter).
std::string check_channel_map(const ChannelMap& m, int counters = 2, int ai_channels = 32);
// The same with the number of AO channels too (the 3-argument form assumes the 6229's 4).
std::string check_channel_map(const ChannelMap& m, int counters, int ai_channels, int ao_channels);

}  // namespace suspd::drivers
