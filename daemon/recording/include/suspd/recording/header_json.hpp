// What recording headers are made of, shared by the daemon's recordings, `suspd sim
// --record` and `suspd replay --record`: gains, the DAQ's calibration, the start time.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "suspd/control/types.hpp"
#include "suspd/drivers/daq.hpp"

namespace suspd::daemon {

// The gain set, nested as in the gains file ({"lambda":…, "adaptive":{"enabled":…}}),
// from the one gain table (control/gain_table.hpp).
nlohmann::json gains_json(const control::Gains& g);

// Now, UTC, ISO 8601 with milliseconds: "2026-12-15T05:40:40.123Z".
std::string iso_utc_now();

// {"maxdata", "ai": [{"slot", "signal", "to_volts": {"origin", "order", "coefficients"}}]}:
// the card's AI layout and raw -> volts polynomials in force (docs/recording.md).
nlohmann::json ai_slots_json(const drivers::AiSlots& slots);

}  // namespace suspd::daemon
