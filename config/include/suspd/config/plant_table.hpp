// The one list of the plant's numeric parameters as the scenario's `plant:` section spells
// them: key, unit, the loader's bounds, and whether it describes the bench itself (what
// `suspd identify` may fit and a plant file holds) or the run's disturbance (time-varying
// mass, d1). The loader, plant files, identify and tune all read this table.
#pragma once
#include <span>
#include <string_view>

#include "suspd/sim/plant.hpp"

namespace suspd::config {

struct PlantField {
    const char* key;        // as in `plant:`: "ms0", "slew", "air.V0"
    const char* unit;       // "kg", "N s/m", ""
    double lo, hi;          // the loader's bounds
    bool lo_open, hi_open;  // open ends
    bool bench;             // a property of the bench (identifiable), not of the scenario
    const char* help;
    double (*get)(const sim::PlantParams&) noexcept;
    void (*set)(sim::PlantParams&, double) noexcept;
};

// In the section's order. \note Pure data.
std::span<const PlantField> plant_fields() noexcept;
// nullptr when no field has this key.
const PlantField* find_plant_field(std::string_view key) noexcept;
// True when v is finite and inside f's bounds.
bool plant_value_ok(const PlantField& f, double v) noexcept;

}  // namespace suspd::config
