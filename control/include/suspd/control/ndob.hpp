// Nonlinear disturbance observer of Eq. (19) (MODEL.md §4), discretised exactly.
//
// Continuous form, x = [x1, x2], f1(x) = [x2, f(x1)], p = [0, g], v = diag(v1, v2):
//   h' = -v h - v (v x + f1(x) + p u),   d^ = h + v x,
// which gives d^' = v (d - d^): each estimate is a first-order lag of its disturbance.
//
// Discretisation (per channel, v diagonal): the h dynamics are linear, so they are solved
// exactly over one period Ts with a = e^(-v Ts). The input deviation u is held over the
// period (the DAC holds it: zero-order hold, exact). The state-dependent forcing
// w(x) = v x + f1(x) is linear in x and is interpolated linearly between the two samples
// (first-order hold), which adds one term to the plain zero-order-hold update:
//   h_k = a h_{k-1} - (1 - a) (w(x_{k-1}) + p u_{k-1}) - c (w(x_k) - w(x_{k-1})),
//   c   = 1 - (1 - a) / (v Ts)        (c -> v Ts / 2 for small v Ts, -> 1 for large).
// With c = 0 this is the zero-order hold of w; that form leaves a steady bias of
// (v Ts / (1 - a) - 1) x1' in d^1 whenever x moves (v Ts / 2 x1' for small v Ts, 4 x1' at
// v Ts = 5). With c,
// the error d - d^ of a constant disturbance decays as exactly e^(-v t) at the samples for
// any v Ts, because x moving linearly is then reproduced exactly.
//
// d/dt d^1 for Eq. (29) is a backward difference of d^1 through a first-order low-pass
// with time constant tau (exact discretisation, b = e^(-Ts/tau); tau = 0: no filter).
#pragma once

#include "suspd/control/types.hpp"

namespace suspd::control {

struct NdobState {
    double h1 = 0.0, h2 = 0.0;  // internal states of Eq. (19)
    double x1 = 0.0, x2 = 0.0;  // the sample the state belongs to (needed for the hold)
    double d1hat = 0.0;         // m/s, Eq. (19)
    double d2hat = 0.0;         // m/s^2, Eq. (19)
    double d1hat_dot = 0.0;     // m/s^2, filtered backward difference of d1hat
};

class Ndob {
public:
    // v1, v2 > 0 (Eq. 31), tau >= 0, Ts > 0, all finite (the caller checks).
    // \note Real-time safe (computes a few exponentials).
    Ndob(const DesignModel& m, double v1, double v2, double d1dot_tau, double Ts) noexcept;

    // h(0) = -v x(0), so d^(0) = 0 and d/dt d^1 = 0. \note Real-time safe.
    void reset(double x1, double x2) noexcept;
    // Next state one period after state(), given the new sample x and the input deviation
    // du = u_applied - u0 held over that period. Commits nothing. The first call after
    // reset() with exactly the reset sample is that same sample (no time passes), so both
    // "reset(x_k); update(x_k)" in one tick and "reset(x_k)" then "update(x_k+1)" are right.
    // \note Real-time: part of the loop tick.
    NdobState predict(double x1, double x2, double du) const noexcept;
    // \note Real-time safe. The caller has checked that s is finite.
    void commit(const NdobState& s) noexcept {
        s_ = s;
        fresh_ = false;
    }
    // predict + commit when finite; returns false (state kept) otherwise.
    // \note Real-time: part of the loop tick.
    bool update(double x1, double x2, double du) noexcept;

    // New gains, keeping d^ continuous (h is re-anchored at the last sample).
    // \note Real-time safe.
    void set_gains(double v1, double v2, double d1dot_tau) noexcept;

    const NdobState& state() const noexcept { return s_; }
    double v1() const noexcept { return ch1_.v; }
    double v2() const noexcept { return ch2_.v; }

private:
    struct Channel {
        double v = 1.0;
        double a = 0.0;            // e^(-v Ts)
        double one_minus_a = 1.0;  // 1 - e^(-v Ts), via expm1
        double c = 0.0;            // first-order-hold weight of the new sample
    };
    static Channel channel(double v, double Ts) noexcept;

    DesignModel m_;
    double Ts_;
    Channel ch1_, ch2_;
    double lp_ = 0.0;  // e^(-Ts/tau) of the d/dt d^1 low-pass
    NdobState s_{};
    bool fresh_ = true;  // no update since reset()
};

}  // namespace suspd::control
