// Helpers for the SimDaq tests: a standard configuration and a recorded run.
#pragma once
#include <cmath>
#include <memory>
#include <vector>

#include "bench_map.hpp"
#include "suspd/drivers/sim_daq.hpp"
#include "suspd/drivers/units.hpp"

namespace suspd::test {

// Bench sensors (16-bit ADC on +-10 V, 1 V/g), 10 kHz plant, 1 kHz control.
inline drivers::SimDaqConfig bench_config() {
    drivers::SimDaqConfig c;
    c.sensors = sim::sensor_level(sim::SensorLevel::Bench);
    return c;
}

// The paper's sine road, Eq. (47): zr = 0.02 sin(pi t).
inline std::shared_ptr<const sim::Road> sine_road() {
    return std::shared_ptr<const sim::Road>(sim::make_sine_road(sim::SineRoadParams{0.02, 0.5}));
}

// A valve command that moves the chassis: 5 V + 1 V sin(2 pi 2 t).
inline double command(double t) { return 5.0 + std::sin(4.0 * M_PI * t); }

struct Tick {
    drivers::Status status;
    drivers::RawInputs raw;
    drivers::Engineering eng;
    double t;
    double valve;  // what the plant was driven with after this tick's write
};

// open, then `n` ticks of read -> convert -> write(command(t)).
inline std::vector<Tick> run(drivers::SimDaq& daq, const drivers::ChannelMap& m, int n) {
    daq.open(m);
    drivers::Units u(m, daq.ai_slots());
    std::vector<Tick> out;
    out.reserve(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
        Tick tk{};
        tk.status = daq.read(tk.raw);
        tk.t = daq.time();
        if (tk.status == drivers::Status::Ok) tk.eng = u.convert(tk.raw);
        daq.write(command(tk.t));
        tk.valve = daq.valve_applied();
        out.push_back(tk);
    }
    return out;
}

inline std::vector<Tick> run(const drivers::SimDaqConfig& c, const drivers::ChannelMap& m, int n) {
    drivers::SimDaq daq(c, sine_road());
    return run(daq, m, n);
}

}  // namespace suspd::test
