#include <cmath>
#include <string_view>

#include "schema.hpp"
#include "suspd/config/plant_table.hpp"

namespace suspd::config::detail {

namespace {
Range range_of(const PlantField& f) { return Range{f.lo, f.hi, f.lo_open, f.hi_open}; }
}  // namespace

void read_plant(Reader& r, sim::PlantParams& p) {
    // Table 1 values are the defaults (sim/plant.hpp); the bounds are the plant table's.
    Reader a = r.section("air");
    for (const PlantField& f : plant_fields()) {
        const std::string_view k(f.key);
        if (k.starts_with("air.")) {
            const std::string leaf(k.substr(4));
            f.set(p, a.number(leaf, f.get(p), range_of(f), f.unit));
        } else {
            f.set(p, r.number(f.key, f.get(p), range_of(f), f.unit));
        }
    }
    if (p.u_max <= p.u_min) r.fail("u_max", "must be above u_min");
    if (p.u0 < p.u_min || p.u0 > p.u_max) r.fail("u0", "must lie in [u_min, u_max]");
    if (p.mass_amp >= p.ms0) r.fail("mass_amp", "must be below ms0 (" + std::to_string(p.ms0) + " kg): the mass would vanish");
    p.mass_weight = r.boolean("mass_weight", p.mass_weight);
    a.finish();
}

void read_design_model(Reader& r, control::DesignModel& m) {
    m.ms0 = r.number("ms0", m.ms0, Range::above(0), "kg");
    m.ks = r.number("ks", m.ks, Range::at_least(0), "N/m");
    m.Aas = r.number("Aas", m.Aas, Range::above(0), "m^2");
    m.kin = r.number("kin", m.kin, Range::above(0), "Pa/V");
}

void read_sensors(Reader& r, std::string& level, sim::SensorParams& s) {
    level = r.choice("level", level, {"ideal", "bench", "stress"});
    sim::SensorLevel lv{};
    sim::parse_sensor_level(level.c_str(), lv);
    const std::uint64_t seed = s.seed;
    s = sim::sensor_level(lv);
    s.seed = seed;
    s.encoder_m_per_count = r.number("encoder_m_per_count", s.encoder_m_per_count, Range::above(0), "m/count");
    s.accel_noise_rms = r.number("accel_noise", s.accel_noise_rms, Range::at_least(0), "m/s^2");
    s.accel_bias = r.number("accel_bias", s.accel_bias, Range::any(), "m/s^2");
    s.accel_range = r.number("accel_range", s.accel_range, Range::above(0), "m/s^2");
    s.ac_corner_hz = r.number("ac_corner_hz", s.ac_corner_hz, Range::at_least(0), "Hz");
    s.accel_v_per_mps2 = r.number("accel_v_per_mps2", s.accel_v_per_mps2, Range::above(0), "V/(m/s^2)");
    s.road_m_per_volt = r.number("road_m_per_volt", s.road_m_per_volt, Range::above(0), "m/V");
    s.seed = static_cast<std::uint64_t>(r.integer("seed", static_cast<long>(s.seed), 0, 1L << 62));
}

}  // namespace suspd::config::detail
