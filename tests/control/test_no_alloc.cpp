// No heap allocation on the control tick: estimator + each controller + metrics (every weighting).
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <numbers>

#include "no_alloc.hpp"
#include "suspd/control/controller_factory.hpp"
#include "suspd/control/estimator.hpp"
#include "suspd/control/metrics.hpp"

using namespace suspd::control;

TEST_CASE("control/no_alloc: 10000 ticks of estimator, every controller and metrics", "[control][no_alloc]") {
    if (!suspd::test::hook_covers_malloc()) WARN("sanitizer build: counting operator new only");
    const double Ts = 1e-3;
    EstimatorParams p3;
    p3.model_ac_coupling = true;
    StateEstimator est(EstimatorParams{}, Ts), est3(p3, Ts);
    Gains adaptive;
    adaptive.adaptive.enabled = true;
    std::unique_ptr<Controller> ctl[] = {
        make_controller(ControllerKind::Passive, DesignModel{}, ValveRange{}, Gains{}, Ts),
        make_controller(ControllerKind::Smc, DesignModel{}, ValveRange{}, Gains{}, Ts),
        make_controller(ControllerKind::SmcNdob, DesignModel{}, ValveRange{}, Gains{}, Ts),
        make_controller(ControllerKind::SmcNdob, DesignModel{}, ValveRange{}, adaptive, Ts),
    };
    MetricsAccumulator metrics(1.0 / Ts, 0.04);
    // One accumulator per weighting: Annex A's four sections and the 1 s MTVV ring
    // (allocated here, in the constructor) on the same tick.
    MetricsAccumulator metrics_wk(1.0 / Ts, 0.04, Weighting::Iso2631Wk);
    MetricsAccumulator metrics_wd(1.0 / Ts, 0.04, Weighting::Iso2631Wd);

    suspd::test::NoAllocScope guard;
    double u_applied[4] = {5.0, 5.0, 5.0, 5.0};
    for (int k = 0; k < 10000; ++k) {
        const double t = k * Ts;
        Measurement m;
        m.x1 = 0.01 * std::sin(std::numbers::pi * t);
        m.x3 = 0.008 * std::sin(std::numbers::pi * t);
        m.zr = 0.02 * std::sin(std::numbers::pi * t);
        m.acc = -0.01 * std::numbers::pi * std::numbers::pi * std::sin(std::numbers::pi * t);
        if (k == 0) {
            est.reset(m);
            est3.reset(m);
        }
        const Estimate e = est.update(m);
        est3.update(m);
        for (int i = 0; i < 4; ++i) {
            ControlInput in;
            in.x1 = e.x1;
            in.x2 = e.x2;
            in.u_applied = u_applied[i];
            if (k == 0) ctl[i]->reset(in);
            if (k == 5000) ctl[i]->set_gains(adaptive);
            const ControlOutput out = ctl[i]->update(in);
            u_applied[i] = out.u_cmd;
            if (i == 2) {
                MetricsSample s;
                s.acc = m.acc;
                s.x1 = e.x1;
                s.deflection = e.x1 - e.x3;
                s.tire_force = 190000.0 * (e.x3 - e.zr);
                s.static_load = 35.5 * 9.81;
                s.saturated = out.saturated;
                metrics.add(s);
                metrics_wk.add(s);
                metrics_wd.add(s);
                if (k == 7000) metrics_wk.reset();  // reset too, mid-run
            }
        }
    }
    const Metrics r = metrics.result();
    const Metrics rk = metrics_wk.result();
    const Metrics rd = metrics_wd.result();
    REQUIRE(guard.allocations() == 0);
    CHECK(metrics.samples() == 10000);
    CHECK(r.rms_acc > 0.0);
    CHECK(metrics_wk.samples() == 2999);  // samples 7001..9999, after the reset at 7000
    CHECK(rk.mtvv > 0.0);
    CHECK(rd.vdv > 0.0);
    CHECK(rd.crest_factor > 0.0);
}
