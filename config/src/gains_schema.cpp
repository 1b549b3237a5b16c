#include "schema.hpp"

namespace suspd::config::detail {

void read_gains(Reader& r, control::Gains& g) {
    // Eq. (31): lambda > 0, eta > 0, v > 0 are necessary for stability.
    g.lambda = r.number("lambda", g.lambda, Range::above(0), "1/s");
    g.eta = r.number("eta", g.eta, Range::above(0), "m/s^2");
    g.v1 = r.number("v1", g.v1, Range::above(0), "1/s");
    g.v2 = r.number("v2", g.v2, Range::above(0), "1/s");
    const std::string sw = r.choice("switching", g.switching == control::SwitchingKind::Sign ? "sign" : "sat",
                                    {"sat", "sign"});
    g.switching = sw == "sign" ? control::SwitchingKind::Sign : control::SwitchingKind::Sat;
    g.phi = r.number("phi", g.phi, Range::above(0), "m/s");
    g.d1dot_tau = r.number("d1dot_tau", g.d1dot_tau, Range::at_least(0), "s");
    Reader a = r.section("adaptive");
    g.adaptive.enabled = a.boolean("enabled", g.adaptive.enabled);
    g.adaptive.kappa = a.number("kappa", g.adaptive.kappa, Range::at_least(0), "1/m");
    g.adaptive.leakage = a.number("leakage", g.adaptive.leakage, Range::at_least(0), "1/s");
    g.adaptive.eta_min = a.number("eta_min", g.adaptive.eta_min, Range::above(0), "m/s^2");
    g.adaptive.eta_max = a.number("eta_max", g.adaptive.eta_max, Range::above(0), "m/s^2");
    if (g.adaptive.eta_max < g.adaptive.eta_min)
        a.fail("eta_max", "must be >= eta_min (" + std::to_string(g.adaptive.eta_min) + ")");
    a.finish();
    if (const char* why = control::check_gains(g)) r.fail("", why);
}

void read_estimator(Reader& r, control::EstimatorParams& e) {
    e.accel_noise = r.number("accel_noise", e.accel_noise, Range::above(0), "m/s^2");
    e.position_noise = r.number("position_noise", e.position_noise, Range::above(0), "m");
    e.model_ac_coupling = r.boolean("model_ac_coupling", e.model_ac_coupling);
    e.ac_corner_hz = r.number("ac_corner_hz", e.ac_corner_hz, Range::at_least(0), "Hz");
    e.wheel_velocity_tau = r.number("wheel_velocity_tau", e.wheel_velocity_tau, Range::at_least(0), "s");
}

}  // namespace suspd::config::detail
