// Bounds that keep the plant model meaningful (the config loader has its own, friendlier ones).
#include <cmath>
#include <stdexcept>
#include <string>

#include "suspd/sim/plant.hpp"

namespace suspd::sim {
namespace {

void require(bool ok, const char* name, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("plant parameter ") + name + ": " + what);
}

}  // namespace

void validate_plant_params(const PlantParams& p) {
    struct Named {
        const char* name;
        double v;
    };
    const Named all[] = {{"ms0", p.ms0}, {"mu", p.mu}, {"ks", p.ks}, {"kt", p.kt}, {"xR", p.xR}, {"g", p.g},
                         {"kin", p.kin}, {"u0", p.u0}, {"u_min", p.u_min}, {"u_max", p.u_max},
                         {"Aas", p.Aas}, {"tau_v", p.tau_v}, {"slew_v_per_s", p.slew_v_per_s},
                         {"cs", p.cs}, {"mass_amp", p.mass_amp}, {"mass_omega", p.mass_omega},
                         {"d1_amp", p.d1_amp}, {"d1_freq", p.d1_freq}, {"air.D", p.air.D},
                         {"air.r", p.air.r}, {"air.V0", p.air.V0}, {"air.P0", p.air.P0},
                         {"air.gamma", p.air.gamma}};
    for (const Named& n : all) require(std::isfinite(n.v), n.name, "must be finite");
    require(p.ms0 > 0.0, "ms0", "must be > 0 kg");
    require(p.mu > 0.0, "mu", "must be > 0 kg");
    require(std::fabs(p.mass_amp) < p.ms0, "mass_amp", "must be below ms0 (the mass would vanish)");
    require(p.ks >= 0.0, "ks", "must be >= 0 N/m");
    require(p.kt > 0.0, "kt", "must be > 0 N/m");
    require(p.xR > 0.0, "xR", "must be > 0 m");
    require(p.g >= 0.0, "g", "must be >= 0 m/s^2");
    require(p.kin >= 0.0, "kin", "must be >= 0 Pa/V");
    require(p.Aas >= 0.0, "Aas", "must be >= 0 m^2");
    require(p.u_min < p.u_max, "u_max", "must be above u_min");
    require(p.u0 >= p.u_min && p.u0 <= p.u_max, "u0", "must lie in [u_min, u_max]");
    require(p.tau_v >= 0.0, "tau_v", "must be >= 0 s");
    require(p.slew_v_per_s >= 0.0, "slew_v_per_s", "must be >= 0 V/s");
    require(p.cs >= 0.0, "cs", "must be >= 0 N s/m");
    require(p.air.D >= 0.0, "air.D", "must be >= 0 m");
    require(p.air.r >= 0.0, "air.r", "must be >= 0 m");
    require(p.air.V0 > 0.0, "air.V0", "must be > 0 m^3");
    require(p.air.P0 >= 0.0, "air.P0", "must be >= 0 Pa");
    // Isothermal to (about) monatomic; AirSpring::volume_factor_near's error bound needs <= 1.7.
    require(p.air.gamma >= 1.0 && p.air.gamma <= 1.7, "air.gamma", "must lie in [1, 1.7]");
}

}  // namespace suspd::sim
