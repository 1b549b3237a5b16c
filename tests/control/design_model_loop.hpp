// Test helper: the controller's own design model, Eqs. (16)-(18), integrated with RK4,
//   x1' = x2 + d1,   x2' = f(x1) + g (u - u0) + d2,
// closed on a Controller at period Ts with the command held over each period (a DAC).
#pragma once
#include "suspd/control/types.hpp"

namespace suspd::test {

struct DesignModelLoop {
    control::DesignModel model{};
    control::ValveRange valve{};
    double Ts = 1e-3;
    int substeps = 20;
    double d1 = 0.0, d2 = 0.0;  // constant disturbances
    double x1 = 0.0, x2 = 0.0, t = 0.0;
    double u_applied = 5.0;     // V, what the valve held over the last period

    control::ControlInput input() const {
        control::ControlInput in;
        in.x1 = x1;
        in.x2 = x2;
        in.u_applied = u_applied;
        return in;
    }
    // One controller tick at the current sample, then the plant over one period.
    control::ControlOutput tick(control::Controller& c) {
        const control::ControlOutput out = c.update(input());
        advance(out.u_cmd);
        return out;
    }
    void advance(double u_cmd) {
        const double du = u_cmd - valve.u0;
        const double h = Ts / substeps;
        auto f1 = [&](double, double v2) { return v2 + d1; };
        auto f2 = [&](double v1, double) { return model.f(v1) + model.g() * du + d2; };
        for (int i = 0; i < substeps; ++i) {
            const double k11 = f1(x1, x2), k12 = f2(x1, x2);
            const double k21 = f1(x1 + h / 2 * k11, x2 + h / 2 * k12), k22 = f2(x1 + h / 2 * k11, x2 + h / 2 * k12);
            const double k31 = f1(x1 + h / 2 * k21, x2 + h / 2 * k22), k32 = f2(x1 + h / 2 * k21, x2 + h / 2 * k22);
            const double k41 = f1(x1 + h * k31, x2 + h * k32), k42 = f2(x1 + h * k31, x2 + h * k32);
            x1 += h / 6 * (k11 + 2 * k21 + 2 * k31 + k41);
            x2 += h / 6 * (k12 + 2 * k22 + 2 * k32 + k42);
        }
        u_applied = u_cmd;
        t += Ts;
    }
};

}  // namespace suspd::test
