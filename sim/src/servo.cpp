// ServoRoad: the road plate's position loop as a second-order lag, solved exactly between
// commands (the command is held, so the error e = zr - r obeys a linear, homogeneous ODE).
#include "suspd/sim/servo.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace suspd::sim {
namespace {

// Below this |q^2 tau^2| the hyperbolic (or circular) functions are replaced by their series
// in x = q^2 tau^2, which has no 1/q and so holds at zeta = 1 (q = 0). The first term left
// out is x^5/10! < 3e-17 of the result there.
constexpr double kSeriesX = 1.0e-2;

}  // namespace

ServoRoad::ServoRoad(const ServoParams& p) : p_(p) {
    if (!(std::isfinite(p.bandwidth_hz) && p.bandwidth_hz > 0.0))
        throw std::invalid_argument("servo: bandwidth_hz must be a positive number of Hz (got " +
                                    std::to_string(p.bandwidth_hz) + ")");
    if (!(std::isfinite(p.damping) && p.damping > 0.0))
        throw std::invalid_argument("servo: damping must be a positive number (got " + std::to_string(p.damping) +
                                    "); 1 is critical damping");
    wn_ = 2.0 * std::numbers::pi * p.bandwidth_hz;
    s_ = -p.damping * wn_;
    q2_ = wn_ * wn_ * ((p.damping - 1.0) * (p.damping + 1.0));  // (zeta - 1)(zeta + 1): exact near 1
    q_ = std::sqrt(std::fabs(q2_));
}

void ServoRoad::reset(double t0, double z0) noexcept {
    t0_ = t0;
    z0_ = z0;
    v0_ = 0.0;
    r_ = z0;
}

// The error dynamics x = (e, v), x' = A x with A = [0 1; -wn^2 2s], s = -zeta wn, has
//   exp(A tau) = e^{s tau} [cosh(q tau) I + sinh(q tau)/q (A - s I)],  q^2 = s^2 - wn^2
// (A's eigenvalues are s +- q; by Cayley-Hamilton (A - sI)^2 = q^2 I). With E = e^{s tau},
// C = cosh(q tau), S = sinh(q tau)/q: m00 = E (C - s S), m01 = E S, m10 = -wn^2 E S,
// m11 = E (C + s S).
ServoRoad::Transition ServoRoad::transition(double tau) const noexcept {
    const double x = q2_ * tau * tau;
    double EC, ES;  // E C and E S
    if (std::fabs(x) < kSeriesX) {
        // cosh(sqrt x) and sinh(sqrt x)/sqrt x as series in x (real for either sign of x).
        const double E = std::exp(s_ * tau);
        const double C = 1.0 + x * (1.0 / 2 + x * (1.0 / 24 + x * (1.0 / 720 + x * (1.0 / 40320))));
        const double S = tau * (1.0 + x * (1.0 / 6 + x * (1.0 / 120 + x * (1.0 / 5040 + x * (1.0 / 362880)))));
        EC = E * C;
        ES = E * S;
    } else if (q2_ > 0.0) {
        // Overdamped: e^{s tau} cosh(q tau) = g (1 + e^{-2 q tau}) / 2 with g = e^{(s + q) tau}
        // (s + q < 0: no overflow for a long tau, where cosh alone would reach infinity), and
        // e^{s tau} sinh(q tau)/q = -g expm1(-2 q tau) / (2 q) (no cancellation for a short one).
        const double g = std::exp((s_ + q_) * tau);
        const double m = std::expm1(-2.0 * q_ * tau);
        EC = 0.5 * g * (2.0 + m);
        ES = -g * m / (2.0 * q_);
    } else {
        // Underdamped: q = i wd, cosh -> cos(wd tau), sinh(q tau)/q -> sin(wd tau)/wd.
        const double E = std::exp(s_ * tau);
        EC = E * std::cos(q_ * tau);
        ES = E * std::sin(q_ * tau) / q_;
    }
    return Transition{EC - s_ * ES, ES, -wn_ * wn_ * ES, EC + s_ * ES};
}

double ServoRoad::zr(double t) const noexcept {
    const Transition m = transition(t > t0_ ? t - t0_ : 0.0);
    // zr = r + e(tau), written about z0 so that tau = 0 gives z0 exactly (m00 = 1, m01 = 0).
    return z0_ + ((m.m00 - 1.0) * (z0_ - r_) + m.m01 * v0_);
}

double ServoRoad::zr_dot(double t) const noexcept {
    const Transition m = transition(t > t0_ ? t - t0_ : 0.0);
    return m.m10 * (z0_ - r_) + m.m11 * v0_;
}

void ServoRoad::command(double t, double r) noexcept {
    if (t > t0_) {
        // The state at t under the old command: the very expressions zr() and zr_dot() use,
        // so the position a caller read at t is the new segment's start to the bit.
        const double z = zr(t);
        const double v = zr_dot(t);
        z0_ = z;
        v0_ = v;
        t0_ = t;
    }
    if (std::isfinite(r)) r_ = r;
}

}  // namespace suspd::sim
