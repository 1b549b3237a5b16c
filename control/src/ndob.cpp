#include "suspd/control/ndob.hpp"

#include <cmath>

namespace suspd::control {

namespace {
bool finite(const NdobState& s) noexcept {
    return std::isfinite(s.h1) && std::isfinite(s.h2) && std::isfinite(s.x1) &&
           std::isfinite(s.x2) && std::isfinite(s.d1hat) && std::isfinite(s.d2hat) &&
           std::isfinite(s.d1hat_dot);
}
// e^(-Ts/tau), 0 for tau = 0 (no filtering).
double lowpass_pole(double tau, double Ts) noexcept { return tau > 0.0 ? std::exp(-Ts / tau) : 0.0; }
}  // namespace

Ndob::Channel Ndob::channel(double v, double Ts) noexcept {
    Channel c;
    c.v = v;
    const double x = v * Ts;
    c.one_minus_a = -std::expm1(-x);   // accurate for small v Ts too
    c.a = 1.0 - c.one_minus_a;
    c.c = 1.0 - c.one_minus_a / x;     // = int_0^Ts v e^(-v (Ts - s)) (s / Ts) ds
    return c;
}

Ndob::Ndob(const DesignModel& m, double v1, double v2, double d1dot_tau, double Ts) noexcept
    : m_(m), Ts_(Ts), ch1_(channel(v1, Ts)), ch2_(channel(v2, Ts)), lp_(lowpass_pole(d1dot_tau, Ts)) {
    reset(0.0, 0.0);
}

void Ndob::reset(double x1, double x2) noexcept {
    s_ = NdobState{};
    s_.x1 = x1;
    s_.x2 = x2;
    s_.h1 = -ch1_.v * x1;  // h(0) = -v x(0): d^(0) = 0
    s_.h2 = -ch2_.v * x2;
    fresh_ = true;
}

NdobState Ndob::predict(double x1, double x2, double du) const noexcept {
    if (fresh_ && x1 == s_.x1 && x2 == s_.x2) return s_;  // the reset sample itself
    const double g = m_.g();
    // w(x) = v x + f1(x), f1 = [x2, f(x1)], at the previous and the new sample.
    const double w1_old = ch1_.v * s_.x1 + s_.x2;
    const double w2_old = ch2_.v * s_.x2 + m_.f(s_.x1);
    const double w1_new = ch1_.v * x1 + x2;
    const double w2_new = ch2_.v * x2 + m_.f(x1);

    NdobState n;
    n.x1 = x1;
    n.x2 = x2;
    // Eq. (19), exact over one period: p = [0, g], so u enters channel 2 only.
    n.h1 = ch1_.a * s_.h1 - ch1_.one_minus_a * w1_old - ch1_.c * (w1_new - w1_old);
    n.h2 = ch2_.a * s_.h2 - ch2_.one_minus_a * (w2_old + g * du) - ch2_.c * (w2_new - w2_old);
    // Eq. (19): d^ = h + v x.
    n.d1hat = n.h1 + ch1_.v * x1;
    n.d2hat = n.h2 + ch2_.v * x2;
    // d/dt d^1 for Eq. (29): low-passed backward difference.
    const double raw = (n.d1hat - s_.d1hat) / Ts_;
    n.d1hat_dot = lp_ * s_.d1hat_dot + (1.0 - lp_) * raw;
    return n;
}

bool Ndob::update(double x1, double x2, double du) noexcept {
    const NdobState n = predict(x1, x2, du);
    if (!finite(n)) return false;
    commit(n);
    return true;
}

void Ndob::set_gains(double v1, double v2, double d1dot_tau) noexcept {
    ch1_ = channel(v1, Ts_);
    ch2_ = channel(v2, Ts_);
    lp_ = lowpass_pole(d1dot_tau, Ts_);
    // Keep d^ where it is: h = d^ - v x at the last sample.
    s_.h1 = s_.d1hat - v1 * s_.x1;
    s_.h2 = s_.d2hat - v2 * s_.x2;
}

}  // namespace suspd::control
