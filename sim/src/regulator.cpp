#include "suspd/sim/regulator.hpp"

#include <algorithm>
#include <cmath>

namespace suspd::sim {

double regulator_voltage(double uv0, double u, double tau_v, double slew, double dt) noexcept {
    const double du = u - uv0;
    if (tau_v <= 0.0) {
        if (slew <= 0.0) return u;
        const double reach = slew * dt;  // the furthest the ramp gets in dt
        return uv0 + std::clamp(du, -reach, reach);
    }
    if (slew <= 0.0 || std::fabs(du) <= slew * tau_v) {
        // uv' = (u - uv)/tau_v  =>  u - uv decays as exp(-t/tau_v).
        return u - du * std::exp(-dt / tau_v);
    }
    // |uv'| = |u - uv|/tau_v would exceed the slew rate: ramp at the slew rate until the
    // remaining error is slew*tau_v (time t1), then decay exponentially from there.
    const double sgn = du > 0.0 ? 1.0 : -1.0;
    const double t1 = (std::fabs(du) - slew * tau_v) / slew;
    if (dt <= t1) return uv0 + sgn * slew * dt;
    return u - sgn * slew * tau_v * std::exp(-(dt - t1) / tau_v);
}

}  // namespace suspd::sim
