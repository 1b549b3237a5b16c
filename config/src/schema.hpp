// The schema of each section, shared by every file that holds it (scenario, gains, daemon).
#pragma once
#include "reader.hpp"
#include "suspd/config/scenario.hpp"
#include "suspd/drivers/channel_map.hpp"

namespace suspd::config::detail {

// Fills `g` from a gains mapping (every key optional, defaults from `g`): the bounds of the
// gain table, then Eq. (31) and the cross-field rules (check_gains).
void read_gains(Reader& r, control::Gains& g);
// The gains as the tree a gains file would hold (every field of the table), for overrides.
YAML::Node gains_tree(const control::Gains& g);
void read_estimator(Reader& r, control::EstimatorParams& e);
void read_plant(Reader& r, sim::PlantParams& p);
// `model:` (ms0, ks, Aas, kin), the controller's design model of Eqs. (16)-(18), onto `m`.
void read_design_model(Reader& r, control::DesignModel& m);
// `level` first (ideal | bench | stress), then per-value overrides.
void read_sensors(Reader& r, std::string& level, sim::SensorParams& s);
void read_road(Reader& r, RoadSpec& road, const std::string& base_dir);
void read_faults(Reader& parent, const std::string& key, std::vector<drivers::Fault>& out);
// `channels:` of a daemon config onto `m` (defaults: bench_wiring_defaults).
void read_channels(Reader& r, drivers::ChannelMap& m);
// The bench's wiring, the same numbers as config/bench.yaml's `channels:`.
void bench_wiring_defaults(drivers::ChannelMap& m);
// `metrics:` (weighting: paper-eq46 | iso2631-wk | iso2631-wd) onto `w` (its default).
void read_metrics(Reader& r, control::Weighting& w);
// Fails at `weighting` when `w` cannot be built at `fs_hz`, the rate named by `rate_key`
// (control::min_sample_rate: Annex A needs 500 Hz).
void check_weighting_rate(const Reader& r, control::Weighting w, double fs_hz, const std::string& rate_key);

}  // namespace suspd::config::detail
