// Classic fourth-order Runge-Kutta step on a fixed-size state (MODEL.md §2: fixed-step RK4).
#pragma once
#include <array>
#include <cstddef>

namespace suspd::sim {

// Where in the step a derivative is evaluated: t, t + h/2 (twice), t + h. Lets a caller
// precompute its time-dependent inputs once per node instead of once per stage.
enum class Rk4Node { Start = 0, Mid = 1, End = 2 };

template <std::size_t N>
using Rk4State = std::array<double, N>;

// \note Real-time safe if f is. One step of the classic RK4 from (t, y) with step h;
// f(Rk4Node, double t, const Rk4State<N>& y) -> Rk4State<N> is the derivative.
// k1 = f(t, y), k2 = f(t + h/2, y + h/2 k1), k3 = f(t + h/2, y + h/2 k2),
// k4 = f(t + h, y + h k3), y+ = y + h/6 (k1 + 2 k2 + 2 k3 + k4).
// rk4_step_from: the same step with k1 = f(t, y) already known (a caller that evaluated the
// derivative at the end of the previous step need not evaluate it again).
template <std::size_t N, class F>
Rk4State<N> rk4_step_from(F&& f, double t, const Rk4State<N>& y, const Rk4State<N>& k1, double h) noexcept {
    const double hh = 0.5 * h;
    const double tm = t + hh;
    Rk4State<N> tmp;
    for (std::size_t i = 0; i < N; ++i) tmp[i] = y[i] + hh * k1[i];
    const Rk4State<N> k2 = f(Rk4Node::Mid, tm, tmp);
    for (std::size_t i = 0; i < N; ++i) tmp[i] = y[i] + hh * k2[i];
    const Rk4State<N> k3 = f(Rk4Node::Mid, tm, tmp);
    for (std::size_t i = 0; i < N; ++i) tmp[i] = y[i] + h * k3[i];
    const Rk4State<N> k4 = f(Rk4Node::End, t + h, tmp);
    const double h6 = h / 6.0;
    Rk4State<N> out;
    for (std::size_t i = 0; i < N; ++i) out[i] = y[i] + h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    return out;
}

template <std::size_t N, class F>
Rk4State<N> rk4_step(F&& f, double t, const Rk4State<N>& y, double h) noexcept {
    return rk4_step_from<N>(f, t, y, f(Rk4Node::Start, t, y), h);
}

}  // namespace suspd::sim
