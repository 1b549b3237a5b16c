// A scenario as the simulated bench: the SimDaq's plant, sensors, rates and faults, and the
// channel map that reads it. Shared by `suspd sim`, `suspd run` on the sim backend and the
// test rigs, so all of them see the same bench.
#pragma once
#include "suspd/config/scenario.hpp"
#include "suspd/drivers/channel_map.hpp"
#include "suspd/drivers/sim_daq.hpp"

namespace suspd::config {

// The SimDaq for `sc`, read at `control_rate_hz` (the scenario's, or the daemon loop's).
drivers::SimDaqConfig sim_daq_config(const Scenario& sc, double control_rate_hz);
// The channel map of the simulated card: the bench's wiring, scaled by the scenario's
// sensor realism, the valve range and bias of its plant.
drivers::ChannelMap sim_channel_map(const Scenario& sc);

}  // namespace suspd::config
