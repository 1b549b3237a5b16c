// The proportional pressure regulator's output voltage (MODEL.md §2, Assumption 1 with
// optional dynamics): an instant follower, or a first-order lag tau_v, and/or a slew limit.
#pragma once

namespace suspd::sim {

// \note Real-time safe. The regulator voltage dt seconds after uv0 with the command u held,
// solved in closed form (so it is exact and stable for any dt, unlike integrating
// uv' = (u - uv)/tau_v inside RK4 when tau_v is shorter than the step):
//   tau_v = 0, slew = 0: uv = u at once;
//   tau_v = 0, slew > 0: uv moves towards u at the slew rate, then stays;
//   tau_v > 0, slew = 0: uv = u - (u - uv0) exp(-dt/tau_v);
//   both: the lag's rate (u - uv)/tau_v is capped at the slew rate, i.e. a ramp until
//         |u - uv| = slew tau_v, then the exponential.
double regulator_voltage(double uv0, double u, double tau_v, double slew, double dt) noexcept;

}  // namespace suspd::sim
