// A plant file: some keys of a scenario's `plant:` section at top level (what
// `suspd identify` writes), e.g. "ms0: 40.2\ncs: 301\ntau_v: 0.024\n". `suspd sim --plant`,
// `suspd tune --plant` and a scenario's `plant_file:` overlay it on the scenario's plant.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "suspd/sim/plant.hpp"

namespace suspd::config {

struct PlantValues {
    std::string file;                                     // where it was read from
    std::vector<std::pair<std::string, double>> values;   // key (plant_table) -> value, file order
};

// Reads and checks a plant file: every key must be a plant_table key (or air.* nested
// under `air:`), every value inside the loader's bounds. Throws ConfigError (file:line:col).
PlantValues load_plant_file(const std::string& path);
// Sets each value on p (no cross-field checks: the scenario loader makes those).
void apply_plant_values(const PlantValues& v, sim::PlantParams& p);

// The text of a plant file holding `keys` of p (plant_table keys; "air.D" goes under
// `air:`), each as the shortest round-trip number with its unit as a comment. `comment`
// lines (split at '\n') go first, each prefixed "# ".
std::string plant_file_text(const sim::PlantParams& p, const std::vector<std::string>& keys,
                            const std::string& comment);

}  // namespace suspd::config
