// Regulator-lag compensation (control/valve_lag.hpp, docs/valve-lag.md): off it is the paper's
// law bit for bit; on, its valve estimate is the plant's regulator, the stage inverts the lag,
// recovers from saturation, switches on live without a kick and allocates nothing.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "design_model_loop.hpp"
#include "no_alloc.hpp"
#include "suspd/control/controller_factory.hpp"
#include "suspd/control/ndob.hpp"
#include "suspd/control/smc.hpp"
#include "suspd/control/smc_ndob.hpp"
#include "suspd/control/switching.hpp"
#include "suspd/control/valve_lag.hpp"
#include "suspd/sim/regulator.hpp"

using namespace suspd::control;
using suspd::test::DesignModelLoop;

namespace {

// The paper's law, Eqs. (19), (26)-(30), written out once more here from MODEL.md §4 (not
// through the controller), so "valve_tau = 0 is the paper's law" is checked against it.
struct PaperLaw {
    DesignModel m;
    ValveRange v;
    Gains k;
    Ndob ndob;
    PaperLaw(const DesignModel& m_, const ValveRange& v_, const Gains& k_, double Ts)
        : m(m_), v(v_), k(k_), ndob(m_, k_.v1, k_.v2, k_.d1dot_tau, Ts) {}
    void reset(const ControlInput& in) { ndob.reset(in.x1, in.x2); }
    double u_raw(const ControlInput& in) {
        REQUIRE(ndob.update(in.x1, in.x2, in.u_applied - v.u0));
        const NdobState& o = ndob.state();
        const double e1 = in.x1 - in.ref.xd, e2 = in.x2 - in.ref.xd_dot;
        const double S = k.lambda * e1 + e2 + o.d1hat;
        const double ueq = (1.0 / m.g()) * (-k.lambda * (e2 + o.d1hat) - m.f(in.x1) - o.d2hat - o.d1hat_dot +
                                            in.ref.xd_ddot);
        const double un = -(1.0 / m.g()) * k.eta * switch_value(k.switching, S, k.phi);
        return v.u0 + ueq + un;
    }
};

// A command sequence with steps, ramps, a sine and saturation at both rails.
double test_command(int k) {
    const double t = k * 1e-3;
    if (k < 200) return 5.0;
    if (k < 400) return 8.5;
    if (k < 500) return 10.0;                    // the rail
    if (k < 700) return 0.0;                     // the other rail
    if (k < 1200) return 5.0 + 3.0 * std::sin(2.0 * std::numbers::pi * 3.0 * t);
    return 2.0 + 0.004 * (k - 1200);             // ramp
}

}  // namespace

TEST_CASE("control/valve_lag: valve_tau = 0 is the paper's law bit for bit", "[control][valve_lag]") {
    // Whatever valve_k and valve_filter_tau say: they are inert while valve_tau = 0.
    for (const double k_v : {Gains{}.valve_k, 3.0, 5000.0}) {
        for (const double tau_f : {Gains{}.valve_filter_tau, 0.0, 0.05}) {
            INFO("valve_k " << k_v << ", valve_filter_tau " << tau_f);
            Gains g;
            g.valve_k = k_v;
            g.valve_filter_tau = tau_f;
            DesignModelLoop loop;
            loop.x1 = 0.02;
            loop.d1 = 0.003;
            loop.d2 = 2.0;
            SmcNdobController c(loop.model, loop.valve, g, loop.Ts);
            PaperLaw ref(loop.model, loop.valve, Gains{}, loop.Ts);
            c.reset(loop.input());
            ref.reset(loop.input());
            for (int k = 0; k < 3000; ++k) {
                const ControlInput in = loop.input();
                const double want = ref.u_raw(in);
                const ControlOutput out = loop.tick(c);
                REQUIRE(out.ok);
                REQUIRE(out.u_raw == want);  // ==, not Approx
                REQUIRE(out.u_cmd == std::clamp(want, loop.valve.u_min, loop.valve.u_max));
                REQUIRE(out.d2hat == ref.ndob.state().d2hat);
            }
        }
    }
}

TEST_CASE("control/valve_lag: SMC with valve_tau = 0 is unchanged too", "[control][valve_lag]") {
    Gains off;
    off.valve_k = 7.0;
    off.valve_filter_tau = 0.02;
    DesignModelLoop a, b;
    a.x1 = b.x1 = 0.015;
    a.d2 = b.d2 = 1.0;
    SmcController ca(a.model, a.valve, Gains{}, a.Ts), cb(b.model, b.valve, off, b.Ts);
    ca.reset(a.input());
    cb.reset(b.input());
    for (int k = 0; k < 2000; ++k) {
        const ControlOutput oa = a.tick(ca), ob = b.tick(cb);
        REQUIRE(oa.u_raw == ob.u_raw);
        REQUIRE(a.x1 == b.x1);
    }
}

TEST_CASE("control/valve_lag: the estimate uv^ is the plant's regulator (sim regulator_voltage)",
          "[control][valve_lag]") {
    // The simulated bench integrates its regulator with regulator_voltage() at every plant
    // step (10 per 1 ms tick in the scenarios); the controller propagates its estimate once
    // per tick from the voltage applied over it. Both are the exact solution of
    // uv' = (u - uv)/tau with u held: equal to rounding, for any input.
    const double Ts = 1e-3;
    for (const double tau : {0.005, 0.02, 0.05, 0.1, 0.3}) {
        INFO("tau " << tau);
        Gains g;
        g.valve_tau = tau;
        ValveLag lag(g, ValveRange{}, Ts);
        lag.reset(5.0);
        double uv_plant = 5.0;
        double worst = 0.0, worst_mean = 0.0;
        for (int k = 0; k < 2000; ++k) {
            const double u = test_command(k);
            // the plant over one tick, 10 steps
            double sum = 0.0;
            const int n = 10;
            for (int i = 0; i < n; ++i) {
                // the mean over the tick, from 100 sub-samples per plant step
                for (int j = 0; j < 100; ++j)
                    sum += suspd::sim::regulator_voltage(uv_plant, u, tau, 0.0, (j + 0.5) * Ts / n / 100.0);
                uv_plant = suspd::sim::regulator_voltage(uv_plant, u, tau, 0.0, Ts / n);
            }
            const ValveLagStep s = lag.propagate(u, false);
            ValveLagStep c = s;
            lag.command(c, 5.0);
            lag.commit(c);
            worst = std::max(worst, std::fabs(lag.uv_hat() - uv_plant));
            worst_mean = std::max(worst_mean, std::fabs(s.uv_mean - sum / (n * 100)));
        }
        CHECK(worst < 1e-12);
        CHECK(worst_mean < 1e-6);  // midpoint rule over 1000 points of an exponential
    }
    // and the same through the controller, which propagates from in.u_applied
    Gains g;
    g.valve_tau = 0.05;
    DesignModelLoop loop;
    SmcNdobController c(loop.model, loop.valve, g, loop.Ts);
    c.reset(loop.input());
    double uv_plant = loop.u_applied;
    c.update(loop.input());  // the reset sample: no time passes
    CHECK(c.valve_lag().uv_hat() == 5.0);
    for (int k = 0; k < 1500; ++k) {
        loop.u_applied = test_command(k);  // what the valve held over the period
        for (int i = 0; i < 10; ++i) uv_plant = suspd::sim::regulator_voltage(uv_plant, loop.u_applied, 0.05, 0.0, 1e-4);
        loop.x1 = 1e-3 * (k + 1);          // a new sample
        REQUIRE(c.update(loop.input()).ok);
        REQUIRE(c.valve_lag().uv_hat() == Approx(uv_plant).margin(1e-12));
    }
}

TEST_CASE("control/valve_lag: unsaturated, the regulator tracks the filtered desired voltage",
          "[control][valve_lag]") {
    // On the exact valve model the stage is the lead-lag (1 + tau s)/(1 + tau_f s): the
    // regulator's voltage follows uv_f (uv* through tau_f) to within a second difference,
    // where without the stage it would lag uv* by tau.
    const double Ts = 1e-3, tau = 0.1;
    Gains g;
    g.valve_tau = tau;
    g.valve_filter_tau = 0.005;
    ValveLag lag(g, ValveRange{}, Ts);
    lag.reset(5.0);
    double uv = 5.0, uv_nocomp = 5.0, u = 5.0;
    double worst_f = 0.0, worst_star = 0.0, worst_nocomp = 0.0;
    for (int k = 0; k < 3000; ++k) {
        const double t = k * Ts;
        const double star = 5.0 + 0.5 * std::sin(2.0 * std::numbers::pi * 2.0 * t);  // 2 Hz, +-0.5 V
        ValveLagStep s = lag.propagate(u, k == 0);
        lag.command(s, star);
        REQUIRE(s.u_raw > 0.0);
        REQUIRE(s.u_raw < 10.0);  // stays inside: the linear case
        lag.commit(s);
        u = s.u_raw;
        uv = suspd::sim::regulator_voltage(uv, u, tau, 0.0, Ts);
        uv_nocomp = suspd::sim::regulator_voltage(uv_nocomp, star, tau, 0.0, Ts);
        if (k > 500) {
            // uv at t_{k+1} against the filter's value extrapolated one tick
            worst_f = std::max(worst_f, std::fabs(uv - s.uv_f));
            worst_star = std::max(worst_star, std::fabs(uv - star));
            worst_nocomp = std::max(worst_nocomp, std::fabs(uv_nocomp - star));
        }
    }
    // A 2 Hz sine lags by ~ (tau_f + Ts) w: 0.5 * 4 pi * 0.006 = 0.038 V; without the stage
    // the 0.1 s lag loses 0.5 * sin(atan(0.4 pi)) ~ 0.39 V.
    CHECK(worst_f < 0.025);
    CHECK(worst_star < 0.05);
    CHECK(worst_nocomp > 0.3);
}

TEST_CASE("control/valve_lag: saturation does not wind up; z then decays at valve_k", "[control][valve_lag]") {
    const double Ts = 1e-3, tau = 0.05;
    Gains g;
    g.valve_tau = tau;
    g.valve_k = 40.0;
    const ValveRange range{};
    ValveLag lag(g, range, Ts);
    lag.reset(5.0);
    double uv = 5.0, u = 5.0, peak = 0.0;
    std::vector<double> z;
    int saturated = 0;
    for (int k = 0; k < 1000; ++k) {
        const double star = k < 10 ? 5.0 : 9.0;  // a 4 V step: the lead asks far beyond 10 V
        ValveLagStep s = lag.propagate(u, k == 0);
        lag.command(s, star);
        lag.commit(s);
        // the estimate is fed the clamped command: it is the plant's valve
        REQUIRE(std::fabs(lag.uv_hat() - uv) < 1e-12);
        u = std::clamp(s.u_raw, range.u_min, range.u_max);
        saturated += s.u_raw > range.u_max ? 1 : 0;
        uv = suspd::sim::regulator_voltage(uv, u, tau, 0.0, Ts);
        peak = std::max(peak, uv);
        z.push_back(s.z);
    }
    CHECK(saturated > 20);                 // the step did saturate the command
    CHECK(peak < 9.0 + 0.01);              // and no overshoot came out of it
    CHECK(uv == Approx(9.0).margin(1e-6)); // settled
    // Out of saturation, in the linear part of the recovery: z_{k+1} = e^(-k Ts) z_k.
    int k0 = 0;
    while (k0 < 999 && !(z[k0] < -0.5)) ++k0;  // z < 0: the valve behind uv_f
    int k1 = k0;
    while (k1 < 999 && z[k1] < -1e-3) ++k1;
    REQUIRE(k1 > k0 + 20);
    const int a = k1 - 15, b = k1 - 5;
    CHECK(z[b] / z[a] == Approx(std::exp(-g.valve_k * Ts * (b - a))).epsilon(0.02));
}

TEST_CASE("control/valve_lag: switching the stage on live is bumpless; k = 1/tau gives the law's command",
          "[control][valve_lag]") {
    DesignModelLoop loop;
    loop.x1 = 0.01;
    loop.d2 = 1.0;
    SmcNdobController c(loop.model, loop.valve, Gains{}, loop.Ts);
    c.reset(loop.input());
    ControlOutput last;
    for (int k = 0; k < 2000; ++k) last = loop.tick(c);
    // Near equilibrium, the law changes the command by little per tick.
    Gains on;
    on.valve_tau = 0.05;
    on.valve_k = 1.0 / on.valve_tau;
    REQUIRE(check_gains(on) == nullptr);
    c.set_gains(on);
    CHECK(c.gains().valve_tau == 0.05);
    const ControlOutput first = loop.tick(c);
    REQUIRE(first.ok);
    CHECK(std::fabs(first.u_cmd - last.u_cmd) < 0.01);
    double max_step = 0.0, prev = first.u_cmd;
    for (int k = 0; k < 500; ++k) {
        const ControlOutput o = loop.tick(c);
        REQUIRE(o.ok);
        max_step = std::max(max_step, std::fabs(o.u_cmd - prev));
        prev = o.u_cmd;
    }
    CHECK(max_step < 0.05);
    // Invalid lag gains are refused and change nothing.
    Gains bad = on;
    bad.valve_k = 0.0;
    CHECK(check_gains(bad) != nullptr);
    c.set_gains(bad);
    CHECK(c.gains().valve_k == on.valve_k);
    bad = on;
    bad.valve_tau = -1e-3;
    CHECK(check_gains(bad) != nullptr);
    bad = on;
    bad.valve_filter_tau = std::nan("");
    CHECK(check_gains(bad) != nullptr);
    // And back off: the paper's law again, d^ continuous.
    const double d2 = c.observer().state().d2hat;
    c.set_gains(Gains{});
    CHECK(c.observer().state().d2hat == d2);
    CHECK(loop.tick(c).ok);
}

TEST_CASE("control/valve_lag: on the design model with a lagging valve the observer no longer "
          "takes the lag for a disturbance", "[control][valve_lag]") {
    // The design model's loop with the regulator lag in it (the plant of MODEL.md §2 without
    // the wheel): with the stage on, d^2 stays at the true d2 = 0 while the law moves the valve.
    struct LagLoop : DesignModelLoop {
        double uv = 5.0, tau = 0.05;
        ControlOutput tick_lag(Controller& c) {
            const ControlOutput out = c.update(input());
            // advance with uv: integrate the regulator at the substeps and feed it as the "command"
            const double u = out.u_cmd;
            const int n = 20;
            for (int i = 0; i < n; ++i) {
                const double uv0 = uv;
                uv = suspd::sim::regulator_voltage(uv0, u, tau, 0.0, Ts / n);
                DesignModelLoop step = *this;
                step.Ts = Ts / n;
                step.substeps = 1;
                step.advance(0.5 * (uv0 + uv));
                x1 = step.x1;
                x2 = step.x2;
            }
            u_applied = u;
            t += Ts;
            return out;
        }
    };
    double worst[2] = {0.0, 0.0};
    for (int on = 0; on < 2; ++on) {
        LagLoop loop;
        loop.x1 = 0.01;
        Gains g;
        g.valve_tau = on ? loop.tau : 0.0;
        SmcNdobController c(loop.model, loop.valve, g, loop.Ts);
        c.reset(loop.input());
        for (int k = 0; k < 1000; ++k) {
            const ControlOutput o = loop.tick_lag(c);
            REQUIRE(o.ok);
            if (k > 5) worst[on] = std::max(worst[on], std::fabs(o.d2hat));
        }
    }
    CHECK(worst[1] < 0.1 * worst[0]);
    CHECK(worst[0] > 0.1);  // the paper's law does see it (m/s^2)
}

TEST_CASE("control/valve_lag: 10000 ticks with the stage on allocate nothing", "[control][valve_lag][no_alloc]") {
    if (!suspd::test::hook_covers_malloc()) WARN("sanitizer build: counting operator new only");
    const double Ts = 1e-3;
    Gains on;
    on.valve_tau = 0.05;
    Gains on2 = on;
    on2.valve_tau = 0.1;
    on2.adaptive.enabled = true;
    std::unique_ptr<Controller> ctl[] = {
        make_controller(ControllerKind::Smc, DesignModel{}, ValveRange{}, on, Ts),
        make_controller(ControllerKind::SmcNdob, DesignModel{}, ValveRange{}, on, Ts),
        make_controller(ControllerKind::SmcNdob, DesignModel{}, ValveRange{}, Gains{}, Ts),
    };
    double u_applied[3] = {5.0, 5.0, 5.0};
    double sum = 0.0;
    std::size_t allocations = 0;
    {
        suspd::test::NoAllocScope guard;
        for (int k = 0; k < 10000; ++k) {
            const double t = k * Ts;
            for (int i = 0; i < 3; ++i) {
                ControlInput in;
                in.x1 = 0.01 * std::sin(std::numbers::pi * t);
                in.x2 = 0.01 * std::numbers::pi * std::cos(std::numbers::pi * t);
                in.u_applied = u_applied[i];
                if (k == 0) ctl[i]->reset(in);
                if (k == 3000) ctl[i]->set_gains(on2);     // a live change of the lag
                if (k == 6000) ctl[i]->set_gains(Gains{});  // off
                if (k == 8000) ctl[i]->set_gains(on);       // on again
                const ControlOutput out = ctl[i]->update(in);
                u_applied[i] = out.u_cmd;
                sum += out.u_cmd;
            }
        }
        allocations = guard.allocations();
    }
    CHECK(allocations == 0);
    CHECK(std::isfinite(sum));
}
