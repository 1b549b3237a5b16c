#include <cmath>

#include "schema.hpp"

namespace suspd::config::detail {

void read_plant(Reader& r, sim::PlantParams& p) {
    // Table 1 values are the defaults (sim/plant.hpp); bounds keep the model meaningful.
    p.ms0 = r.number("ms0", p.ms0, Range::above(0), "kg");
    p.mu = r.number("mu", p.mu, Range::above(0), "kg");
    p.ks = r.number("ks", p.ks, Range::at_least(0), "N/m");
    p.kt = r.number("kt", p.kt, Range::above(0), "N/m");
    p.xR = r.number("xR", p.xR, Range::above(0), "m");
    p.g = r.number("g", p.g, Range::at_least(0), "m/s^2");
    p.kin = r.number("kin", p.kin, Range::above(0), "Pa/V");
    p.u0 = r.number("u0", p.u0, Range::closed(0, 10), "V");
    p.u_min = r.number("u_min", p.u_min, Range::closed(-10, 10), "V");
    p.u_max = r.number("u_max", p.u_max, Range::closed(-10, 10), "V");
    if (p.u_max <= p.u_min) r.fail("u_max", "must be above u_min");
    if (p.u0 < p.u_min || p.u0 > p.u_max) r.fail("u0", "must lie in [u_min, u_max]");
    p.tau_v = r.number("tau_v", p.tau_v, Range::at_least(0), "s");
    p.slew_v_per_s = r.number("slew", p.slew_v_per_s, Range::at_least(0), "V/s");
    p.cs = r.number("cs", p.cs, Range::at_least(0), "N s/m");
    p.mass_amp = r.number("mass_amp", p.mass_amp, Range::at_least(0), "kg");
    if (p.mass_amp >= p.ms0) r.fail("mass_amp", "must be below ms0 (" + std::to_string(p.ms0) + " kg): the mass would vanish");
    p.mass_omega = r.number("mass_omega", p.mass_omega, Range::at_least(0), "rad/s");
    p.mass_weight = r.boolean("mass_weight", p.mass_weight);
    p.d1_amp = r.number("d1_amp", p.d1_amp, Range::at_least(0), "m/s");
    p.d1_freq = r.number("d1_freq", p.d1_freq, Range::at_least(0), "Hz");
    Reader a = r.section("air");
    p.air.D = a.number("D", p.air.D, Range::above(0), "m");
    p.air.r = a.number("r", p.air.r, Range::above(0), "m");
    p.air.V0 = a.number("V0", p.air.V0, Range::above(0), "m^3");
    p.air.P0 = a.number("P0", p.air.P0, Range::above(0), "Pa");
    p.air.gamma = a.number("gamma", p.air.gamma, Range::closed(1.0, 1.67), "");
    a.finish();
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
