// The schema of each section, shared by every file that holds it (scenario, gains, daemon).
#pragma once
#include "reader.hpp"
#include "suspd/config/scenario.hpp"

namespace suspd::config::detail {

// Fills `g` from a gains mapping (every key optional, defaults from `g`); Eq. (31) bounds.
void read_gains(Reader& r, control::Gains& g);
void read_estimator(Reader& r, control::EstimatorParams& e);
void read_plant(Reader& r, sim::PlantParams& p);
// `level` first (ideal | bench | stress), then per-value overrides.
void read_sensors(Reader& r, std::string& level, sim::SensorParams& s);
void read_road(Reader& r, RoadSpec& road, const std::string& base_dir);
void read_faults(Reader& parent, const std::string& key, std::vector<drivers::Fault>& out);

}  // namespace suspd::config::detail
