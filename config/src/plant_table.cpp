// The plant's numeric parameters, one row each (see plant_table.hpp). The bounds are the
// loader's: wider than "realistic", narrow enough that the model stays meaningful.
#include "suspd/config/plant_table.hpp"

#include <cmath>

namespace suspd::config {
namespace {

constexpr double kInf = 1e300;

#define SUSPD_PLANT(key, member, unit, lo, hi, lo_open, hi_open, bench, help)                              \
    PlantField {                                                                                          \
        key, unit, lo, hi, lo_open, hi_open, bench, help,                                                 \
            [](const sim::PlantParams& p) noexcept -> double { return p.member; },                        \
            [](sim::PlantParams& p, double v) noexcept { p.member = v; }                                  \
    }

const PlantField kFields[] = {
    SUSPD_PLANT("ms0", ms0, "kg", 0, kInf, true, false, true, "nominal sprung mass (Table 1)"),
    SUSPD_PLANT("mu", mu, "kg", 0, kInf, true, false, true, "unsprung mass (Table 1)"),
    SUSPD_PLANT("ks", ks, "N/m", 0, kInf, false, false, true, "mechanical springs, Eq. (3)"),
    SUSPD_PLANT("kt", kt, "N/m", 0, kInf, true, false, true, "tyre stiffness, Eq. (4)"),
    SUSPD_PLANT("xR", xR, "m", 0, kInf, true, false, true, "rattle space (A.1)"),
    SUSPD_PLANT("g", g, "m/s^2", 0, kInf, false, false, false, "gravity"),
    SUSPD_PLANT("kin", kin, "Pa/V", 0, kInf, true, false, true, "regulator gain, P = kin u, Eq. (9)"),
    SUSPD_PLANT("u0", u0, "V", 0, 10, false, false, false, "bias voltage (static equilibrium)"),
    SUSPD_PLANT("u_min", u_min, "V", -10, 10, false, false, false, "regulator input range, low end"),
    SUSPD_PLANT("u_max", u_max, "V", -10, 10, false, false, false, "regulator input range, high end"),
    SUSPD_PLANT("Aas", Aas, "m^2", 0, kInf, false, false, true, "actuator working area, Eq. (8)"),
    SUSPD_PLANT("tau_v", tau_v, "s", 0, kInf, false, false, true, "regulator first-order lag (0: none)"),
    SUSPD_PLANT("slew", slew_v_per_s, "V/s", 0, kInf, false, false, true, "regulator slew limit (0: none)"),
    SUSPD_PLANT("cs", cs, "N s/m", 0, kInf, false, false, true, "damper between chassis and wheel, Eq. (3)"),
    SUSPD_PLANT("mass_amp", mass_amp, "kg", 0, kInf, false, false, false, "ms(t) = ms0 + mass_amp sin(mass_omega t)"),
    SUSPD_PLANT("mass_omega", mass_omega, "rad/s", 0, kInf, false, false, false, "of the time-varying mass"),
    SUSPD_PLANT("d1_amp", d1_amp, "m/s", 0, kInf, false, false, false, "mismatched disturbance, Eq. (12)"),
    SUSPD_PLANT("d1_freq", d1_freq, "Hz", 0, kInf, false, false, false, "of d1, Eq. (12)"),
    SUSPD_PLANT("air.D", air.D, "m", 0, kInf, true, false, true, "bellows diameter, Eq. (6)"),
    SUSPD_PLANT("air.r", air.r, "m", 0, kInf, true, false, true, "bellows radius r, Eq. (6)"),
    SUSPD_PLANT("air.V0", air.V0, "m^3", 0, kInf, true, false, true, "air volume at rest, Eq. (6)"),
    SUSPD_PLANT("air.P0", air.P0, "Pa", 0, kInf, true, false, true, "ambient pressure, Eq. (6)"),
    SUSPD_PLANT("air.gamma", air.gamma, "", 1.0, 1.67, false, false, true, "polytropic exponent, Eq. (6)"),
};
#undef SUSPD_PLANT

}  // namespace

std::span<const PlantField> plant_fields() noexcept { return kFields; }

const PlantField* find_plant_field(std::string_view key) noexcept {
    for (const PlantField& f : kFields)
        if (key == f.key) return &f;
    return nullptr;
}

bool plant_value_ok(const PlantField& f, double v) noexcept {
    if (!std::isfinite(v)) return false;
    if (f.lo_open ? !(v > f.lo) : !(v >= f.lo)) return false;
    if (f.hi_open ? !(v < f.hi) : !(v <= f.hi)) return false;
    return true;
}

}  // namespace suspd::config
