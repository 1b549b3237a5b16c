#include "suspd/offline/sim_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <exception>
#include <stdexcept>
#include <thread>

#include "suspd/config/sim_bench.hpp"
#include "suspd/realtime/pipeline.hpp"

namespace suspd::daemon {

const char* trace_header() noexcept {
    return "t,zr,x1,x2,x3,x4,acc,rsd,rtf,d1,x1_hat,x2_hat,d1hat,d2hat,S,u\n";
}

namespace {

// Metrics from the plant's truth at every plant substep (MODEL.md §6: "from the plant").
struct TruthSink {
    control::MetricsAccumulator metrics;
    bool saturated = false;  // the controller's saturation flag of the current tick
    static void observe(void* ctx, const sim::Plant& p, double /*valve_v*/) {
        auto* self = static_cast<TruthSink*>(ctx);
        const sim::PlantState& s = p.state();
        const sim::PlantOutputs& o = p.outputs();
        control::MetricsSample m;
        m.acc = o.acc;
        m.x1 = s.x1;
        m.deflection = s.x1 - s.x3;
        m.tire_force = o.Ft;
        m.static_load = o.static_load;
        m.saturated = self->saturated;
        m.liftoff = o.liftoff;
        self->metrics.add(m);
    }
};

void write_trace_row(std::ostream& os, const sim::Plant& p, const TickRecord& r, double t) {
    const sim::PlantState& s = p.state();
    const sim::PlantOutputs& o = p.outputs();
    char buf[512];
    const int n = std::snprintf(
        buf, sizeof buf, "%.4f,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.5f\n", t,
        o.zr, s.x1, s.x2, s.x3, s.x4, o.acc, (s.x1 - s.x3) / p.params().xR,
        o.static_load > 0 ? o.Ft / o.static_load : 0.0, o.d1, r.x1, r.x2, r.d1hat, r.d2hat, r.S, r.u_out);
    os.write(buf, n);
}

}  // namespace

SimRunResult run_scenario(const config::Scenario& sc, control::ControllerKind kind, std::ostream* trace,
                          const SimRunExtras& extras) {
    SimRunResult res;
    res.kind = kind;
    const double Ts = 1.0 / sc.control_rate_hz;
    std::shared_ptr<const sim::Road> road = extras.road;
    if (!road) road = config::make_road(sc.road);
    drivers::SimDaq daq(config::sim_daq_config(sc, sc.control_rate_hz), road);
    const drivers::ChannelMap map = config::sim_channel_map(sc);
    daq.open(map);
    Pipeline pipe(daq, map, pipeline_spec(sc, kind));
    Tick& tick = pipe.tick();

    TruthSink sink{control::MetricsAccumulator(sc.plant_rate_hz, sc.plant.xR, sc.metrics_weighting)};
    daq.set_truth_observer(&TruthSink::observe, &sink);

    const long n = std::lround(sc.duration * sc.control_rate_hz);
    for (long k = 0; k < n; ++k) {
        const double t = static_cast<double>(k) * Ts;
        const TickRecord& r = tick.run(static_cast<std::uint64_t>(k), std::llround(t * 1e9), 0);
        if (!daq.plant_ok()) {
            res.plant_failed = true;
            res.fail_time = daq.plant().time();
            const char* which = daq.plant().nonfinite_state();
            res.fail_state = which != nullptr ? which : "?";
            break;
        }
        if (k == 0) tick.arm(nullptr);
        sink.saturated = r.saturated != 0;
        if (r.state == LoopState::Fault && res.fault.empty()) {
            res.fault = to_string(r.fault);
            res.fault_time = t;
        }
        if (trace != nullptr) write_trace_row(*trace, daq.plant(), r, t);
        if (extras.record != nullptr) extras.record->append(r);
        ++res.ticks;
    }
    res.metrics = sink.metrics.result();
    return res;
}

std::vector<SimRunResult> run_all(const config::Scenario& sc, const std::string& trace_dir,
                                  const SimRunExtras& extras) {
    const std::size_t n = sc.controllers.size();
    std::vector<SimRunResult> out(n);
    std::vector<std::ofstream> traces(n);
    if (!trace_dir.empty()) {
        std::filesystem::create_directories(trace_dir);
        for (std::size_t i = 0; i < n; ++i) {
            const auto path = std::filesystem::path(trace_dir) /
                              (sc.name + "-" + control::to_string(sc.controllers[i]) + ".csv");
            traces[i].open(path);
            if (!traces[i]) throw std::runtime_error(path.string() + ": cannot write the trace");
            traces[i] << trace_header();
        }
    }
    std::vector<std::exception_ptr> errors(n);
    auto job = [&](std::size_t i) {
        try {
            out[i] = run_scenario(sc, sc.controllers[i], trace_dir.empty() ? nullptr : &traces[i], extras);
        } catch (...) {
            errors[i] = std::current_exception();
        }
    };
    // Each run owns its objects, so running them side by side changes no result.
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> pool;
    std::size_t next = 0;
    while (next < n) {
        pool.clear();
        for (unsigned c = 0; c < cores && next < n; ++c, ++next) pool.emplace_back(job, next);
        for (auto& t : pool) t.join();
    }
    for (auto& e : errors)
        if (e) std::rethrow_exception(e);
    return out;
}

}  // namespace suspd::daemon
