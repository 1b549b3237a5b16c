// The road plate's servo drive as the simulated bench sees it: the drive closes its own
// position loop, which from the card looks like a second-order lag from the commanded to the
// actual plate position,
//   zr'' = wn^2 (r - zr) - 2 zeta wn zr',   wn = 2 pi bandwidth_hz,
// with the command r held between writes (the DAC's zero-order hold). Between writes the
// response is exact (the 2x2 matrix exponential in closed form), so the plant's RK4 nodes
// see the road the drive would produce, not an interpolation.
#pragma once

#include "suspd/sim/road.hpp"

namespace suspd::sim {

struct ServoParams {
    double bandwidth_hz = 10.0;  // natural frequency of the closed position loop
    double damping = 0.7;        // zeta
};

// A Road whose zr(t) is the servo's response to the commands written so far. Not shared
// between threads; \note every member is real-time safe after construction.
class ServoRoad final : public Road {
public:
    // Throws std::invalid_argument unless bandwidth_hz > 0 and damping > 0 (finite).
    explicit ServoRoad(const ServoParams& p);
    // At rest at `z0` (m), command z0, at time t0.
    void reset(double t0 = 0.0, double z0 = 0.0) noexcept;
    // From time t on (t >= the last command's time), the command is r (m). The state at t
    // is the exact response to the previous command up to t, so the position and velocity
    // are continuous across a command. A t before the last command's time counts as that
    // time; a non-finite r keeps the command in force.
    void command(double t, double r) noexcept;
    // The plate's position and velocity at t >= the last command's time (exact; an earlier t
    // gives the state at the last command's time).
    double zr(double t) const noexcept override;
    double zr_dot(double t) const noexcept;
    double last_command() const noexcept { return r_; }
    const ServoParams& params() const noexcept { return p_; }

private:
    // exp(A tau) of the error dynamics (e = zr - r, v = zr'): e(tau) = m00 e0 + m01 v0,
    // v(tau) = m10 e0 + m11 v0.
    struct Transition {
        double m00, m01, m10, m11;
    };
    Transition transition(double tau) const noexcept;

    ServoParams p_;
    double wn_ = 0.0;
    double s_ = 0.0;   // -zeta wn, the eigenvalues' mean
    double q2_ = 0.0;  // q^2 = s^2 - wn^2 = wn^2 (zeta^2 - 1): > 0 overdamped, < 0 underdamped
    double q_ = 0.0;   // sqrt(|q^2|)
    double t0_ = 0.0, z0_ = 0.0, v0_ = 0.0, r_ = 0.0;  // state at t0_, command since t0_
};

}  // namespace suspd::sim
