// One control tick: estimator.update + SMC-NDOB update + metrics.add (target: median <= 250 ns).
// Run: build-NAME/bench/suspd_bench_control   (not a test: it measures wall-clock time)
#define CATCH_CONFIG_MAIN
#define CATCH_CONFIG_ENABLE_BENCHMARKING
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "suspd/control/controller_factory.hpp"
#include "suspd/control/estimator.hpp"
#include "suspd/control/metrics.hpp"

using namespace suspd::control;

namespace {

constexpr double kTs = 1e-3;

// The loop's per-tick work, over a precomputed 1 s of sensor data (so nothing constant-folds).
class Tick {
public:
    Tick()
        : est_(EstimatorParams{}, kTs),
          ctl_(make_controller(ControllerKind::SmcNdob, DesignModel{}, ValveRange{}, Gains{}, kTs)),
          metrics_(1.0 / kTs, 0.04) {
        for (std::size_t k = 0; k < data_.size(); ++k) {
            const double t = static_cast<double>(k) * kTs, w = std::numbers::pi;
            data_[k].x1 = 0.01 * std::sin(w * t) + 1e-5 * std::sin(377.0 * t);
            data_[k].x3 = 0.015 * std::sin(w * t);
            data_[k].zr = 0.02 * std::sin(w * t);
            data_[k].acc = -0.01 * w * w * std::sin(w * t);
        }
        est_.reset(data_[0]);
        ctl_->reset(ControlInput{});
    }
    // \note Mirrors the real-time tick: estimate -> control -> record the metrics.
    double operator()() noexcept {
        const Measurement& m = data_[i_];
        i_ = (i_ + 1) % data_.size();
        const Estimate e = est_.update(m);
        ControlInput in;
        in.x1 = e.x1;
        in.x2 = e.x2;
        in.u_applied = u_;
        const ControlOutput out = ctl_->update(in);
        u_ = out.u_cmd;
        MetricsSample s;
        s.acc = m.acc;
        s.x1 = e.x1;
        s.deflection = e.x1 - e.x3;
        s.tire_force = 190000.0 * (e.x3 - e.zr);
        s.static_load = 35.5 * 9.81;
        s.saturated = out.saturated;
        metrics_.add(s);
        return u_;
    }

private:
    std::array<Measurement, 1000> data_{};
    std::size_t i_ = 1;
    double u_ = 5.0;
    StateEstimator est_;
    std::unique_ptr<Controller> ctl_;
    MetricsAccumulator metrics_;
};

}  // namespace

TEST_CASE("control tick (Catch2 BENCHMARK: mean)", "[bench]") {
    Tick tick;
    BENCHMARK("estimator + smc-ndob + metrics") { return tick(); };
}

TEST_CASE("control tick (median of batches)", "[bench]") {
    // Median over 301 batches of 10000 ticks each: robust to the odd preemption.
    Tick tick;
    constexpr int kBatch = 10000, kBatches = 301;
    volatile double sink = 0.0;
    for (int i = 0; i < kBatch; ++i) sink = sink + tick();  // warm-up
    std::vector<double> ns_per_tick;
    ns_per_tick.reserve(kBatches);
    for (int b = 0; b < kBatches; ++b) {
        double acc = 0.0;
        const auto t0 = std::chrono::steady_clock::now();
        for (int i = 0; i < kBatch; ++i) acc += tick();
        const auto t1 = std::chrono::steady_clock::now();
        sink = sink + acc;
        ns_per_tick.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / kBatch);
    }
    std::sort(ns_per_tick.begin(), ns_per_tick.end());
    const double median = ns_per_tick[kBatches / 2];
    std::printf("control tick: median %.1f ns, min %.1f ns, max %.1f ns (batches of %d, target <= 250 ns)\n",
                median, ns_per_tick.front(), ns_per_tick.back(), kBatch);
    CHECK(median <= 250.0);
}

TEST_CASE("metrics add, per weighting (Catch2 BENCHMARK: mean)", "[bench]") {
    // The accumulator alone: Eq. (46)'s two sections or Annex A's three/four, plus the
    // 1 s MTVV ring; at the plant's 10 kHz this runs 10 times per control tick.
    for (Weighting w : {Weighting::PaperEq46, Weighting::Iso2631Wk, Weighting::Iso2631Wd}) {
        MetricsAccumulator m(10000.0, 0.04, w);
        std::array<double, 1000> acc{};
        for (std::size_t k = 0; k < acc.size(); ++k) acc[k] = std::sin(0.0377 * static_cast<double>(k));
        std::size_t i = 0;
        BENCHMARK(std::string("metrics.add, ") + to_string(w)) {
            MetricsSample s;
            s.acc = acc[i];
            i = (i + 1) % acc.size();
            m.add(s);
            return m.samples();
        };
    }
}
