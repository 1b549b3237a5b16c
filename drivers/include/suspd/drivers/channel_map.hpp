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
    int zero_samples = 500;     // samples averaged at rest before arming
};

// Returns an empty string when the map is usable on a card with `counters`
// counters and `ai_channels` analog inputs, else the reason (e.g. a third counter).
std::string check_channel_map(const ChannelMap& m, int counters = 2, int ai_channels = 32);
// The same with the number of AO channels too (the 3-argument form assumes the 6229's 4).
std::string check_channel_map(const ChannelMap& m, int counters, int ai_channels, int ao_channels);

}  // namespace suspd::drivers
