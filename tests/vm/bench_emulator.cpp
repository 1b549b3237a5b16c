// The simulated bench behind a comedi_test device, for the closed-loop VM test: the truth
// plant (sim::Plant, MODEL.md §2) runs in real time, driven by the valve voltage the controller
// writes to AO valve_ch (read back through the AI loopback of that channel), and its "sensor"
// signals go out on AO channels, which the controller reads back on the same AI channels:
//   AO 0 chassis zs, AO 1 wheel zu, AO 2 road zr   (m -> V: 1 / --m-per-volt)
//   AO --accel-ch (3) chassis acceleration zs''    (--accel-v-per-g, 1 V/g)
// At the end it prints its truth metrics (control::MetricsAccumulator, MODEL.md §6, fed at
// every RK4 step as `suspd sim` feeds them) as one JSON line on stdout and exits 0, or 1 on an
// I/O error, a refused plant step or a loopback mismatch. Example:
//   bench_emulator --rate 1000 --duration 15 --scenario paper-bump --valve-ch 4 --m-per-volt 0.01
// comedi_test's AO channels power up at mid-scale, 0 V: a valve at 0 V is u0 - 5 V, a hard
// pull down. Start the controller first, or pass --valve-init 5 so the bench starts at u0.
// --lockstep starts each period on the controller's new valve command (lockstep.hpp) instead
// of a free-running clock: the closed-loop test's mode.
// --duration 0 only publishes the bench at rest (sensors at zero, --valve-init if given) and
// exits; --read-valve only reads the valve channel's loopback code, prints it and exits.
// Plant time advances one period per period whatever the wall clock does (under TCG the guest
// may run slower than real time): plant_time_s / wall_s in the JSON is the real-time factor.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "bench_io.hpp"
#include "lockstep.hpp"
#include "suspd/control/metrics.hpp"
#include "suspd/sim/plant.hpp"
#include "suspd/sim/road.hpp"
#include "suspd/sim/sensors.hpp"

namespace {

using suspd::vmtest::BenchIo;
using suspd::vmtest::kSensorCount;

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

struct Options {
    double rate = 1000.0;        // Hz, emulator period
    double duration = 15.0;      // s
    std::string scenario = "paper-bump";
    unsigned valve_ch = 4;
    unsigned accel_ch = 3;       // AO channel of the acceleration signal
    bool read_valve = false;     // only read the valve channel back
    double m_per_volt = 0.01;    // m/V of the three position signals
    double accel_v_per_g = 1.0;  // V/g of the acceleration signal (sensors "none")
    std::string sensors = "none";  // none | ideal | bench | stress (sim::sensor_level)
    std::string device = "/dev/comedi0";
    std::optional<double> valve_init;  // V written to the valve channel before starting
    double plant_hz = 10000.0;   // RK4 rate (MODEL.md §2: 10 kHz)
    int rt_priority = 0;         // SCHED_FIFO priority, 0 for none
    bool lockstep = false;       // periods paced by the controller's valve writes
    double poll_us = 200.0;      // us, valve reads while waiting in lock-step
};

std::unique_ptr<suspd::sim::Road> make_road(const std::string& scenario) {
    using namespace suspd::sim;
    if (scenario == "paper-bump" || scenario == "bump") return make_bump_road(BumpRoadParams{});  // Eq. (48), scale 0.2
    if (scenario == "paper-sine" || scenario == "sine") return make_sine_road(SineRoadParams{});  // Eq. (47)
    if (scenario == "flat") return make_sine_road(SineRoadParams{0.0, 0.5});
    throw std::invalid_argument("unknown scenario '" + scenario + "' (paper-bump, paper-sine, flat)");
}

// Plant state -> the four sensor voltages. "none" is the plain linear scaling; a named level
// also quantises the positions to its encoder resolution and runs the accelerometer model
// (AC coupling, noise, clipping) of sim::Accelerometer.
class SensorChain {
public:
    SensorChain(const Options& o, double g, double fs)
        : v_per_m_(1.0 / o.m_per_volt), v_per_mps2_(o.accel_v_per_g / g) {
        if (o.sensors == "none") return;
        suspd::sim::SensorLevel level{};
        if (!suspd::sim::parse_sensor_level(o.sensors.c_str(), level))
            throw std::invalid_argument("unknown sensor level '" + o.sensors + "' (none, ideal, bench, stress)");
        const suspd::sim::SensorParams p = suspd::sim::sensor_level(level);
        m_per_count_ = p.encoder_m_per_count;
        accel_.emplace(p, fs);
    }
    // \note Real-time safe.
    std::array<double, kSensorCount> volts(const suspd::sim::PlantState& s,
                                           const suspd::sim::PlantOutputs& out) noexcept {
        std::array<double, kSensorCount> v{};
        v[suspd::vmtest::kChassis] = quantise(s.x1) * v_per_m_;
        v[suspd::vmtest::kWheel] = quantise(s.x3) * v_per_m_;
        v[suspd::vmtest::kRoad] = quantise(out.zr) * v_per_m_;
        v[suspd::vmtest::kAccel] = accel_ ? accel_->volts(out.acc) : out.acc * v_per_mps2_;
        return v;
    }

private:
    double quantise(double x) const noexcept {
        return m_per_count_ > 0.0 ? std::floor(x / m_per_count_) * m_per_count_ : x;  // as sim::Encoder
    }
    double v_per_m_, v_per_mps2_;
    double m_per_count_ = 0.0;
    std::optional<suspd::sim::Accelerometer> accel_;
};

struct RunStats {
    long periods = 0;
    long late_periods = 0;      // the work of a period ended after its deadline
    double max_late_us = 0.0;
    long io_errors = 0;
    double wall_s = 0.0;        // s, monotonic time the loop took (plant time / wall_s: real-time factor)
    const char* refused = nullptr;  // what the plant refused, if a step failed
    double valve_min = INFINITY, valve_max = -INFINITY, valve_sum = 0.0;
};

long long ns_of(const timespec& t) { return static_cast<long long>(t.tv_sec) * 1000000000LL + t.tv_nsec; }
timespec timespec_of(long long ns) { return timespec{static_cast<time_t>(ns / 1000000000LL), static_cast<long>(ns % 1000000000LL)}; }

void setup_realtime(int priority) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
        std::fprintf(stderr, "bench_emulator: mlockall failed (%s); running unlocked\n", std::strerror(errno));
    if (priority > 0) {
        sched_param sp{};
        sp.sched_priority = priority;
        if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
            std::fprintf(stderr, "bench_emulator: SCHED_FIFO %d refused (%s)\n", priority, std::strerror(errno));
    }
}

// The period (whole nanoseconds, as the sleeps use it) and its RK4 substeps.
struct Timing {
    long long period_ns;
    int substeps;
    double h;  // s, RK4 step
    long n;    // periods to run
};
Timing timing_of(const Options& o) {
    Timing t{};
    t.period_ns = std::llround(1.0e9 / o.rate);
    const double period = static_cast<double>(t.period_ns) * 1.0e-9;
    t.substeps = std::max(1, static_cast<int>(std::lround(o.plant_hz * period)));
    t.h = period / t.substeps;
    t.n = std::lround(o.duration / period);
    return t;
}

// \note Real-time: the loop allocates nothing; every object is built before it starts.
// Plant time advances by exactly one period per iteration whatever the wall clock does, so a
// late period delays the plant rather than making it jump; late periods are counted.
// With `lockstep`, its waits replace the clock's (period 0 starts at once).
void run(const Timing& tm, BenchIo& io, suspd::sim::Plant& plant, const suspd::sim::Road& road,
         SensorChain& sensors, suspd::control::MetricsAccumulator& metrics, RunStats& st,
         suspd::vmtest::Lockstep* lockstep) {
    const long long period_ns = tm.period_ns;
    const auto& p = plant.params();
    // The valve counts as saturated within half a code of a rail: 0 V reads back as the code
    // nearest to it, 0.15 mV above on +-10 V / 16 bit.
    const double half_lsb = 0.5 * (io.range().max - io.range().min) / static_cast<double>(io.maxdata());

    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    const long long start = ns_of(now);
    long long next = start;
    struct WallClock {  // records the loop's duration on every way out
        RunStats& st;
        long long start;
        ~WallClock() {
            timespec end{};
            clock_gettime(CLOCK_MONOTONIC, &end);
            st.wall_s = static_cast<double>(ns_of(end) - start) * 1.0e-9;
        }
    } wall{st, start};
    for (long k = 0; k < tm.n && g_stop == 0; ++k) {
        lsampl_t code = 0;
        if (!(lockstep != nullptr && k > 0 ? lockstep->wait(io, code) : io.read_valve_code(code))) {
            ++st.io_errors;
            return;
        }
        if (lockstep != nullptr && k == 0) lockstep->start(start, code);
        const double u = io.to_volts(code);
        const bool saturated = u <= p.u_min + half_lsb || u >= p.u_max - half_lsb;
        for (int i = 0; i < tm.substeps; ++i) {
            if (!plant.step(u, tm.h, road)) {
                st.refused = plant.nonfinite_state();
                return;
            }
            // The truth at every RK4 step, as suspd sim's metrics see it.
            const auto& s = plant.state();
            const auto& out = plant.outputs();
            suspd::control::MetricsSample m;
            m.acc = out.acc;
            m.x1 = s.x1;
            m.deflection = s.x1 - s.x3;  // Eq. (A.1)
            m.tire_force = out.Ft;       // Eq. (A.2)
            m.static_load = out.static_load;
            m.saturated = saturated;
            m.liftoff = out.liftoff;
            metrics.add(m);
        }
        if (!io.write_sensors(sensors.volts(plant.state(), plant.outputs()))) {
            ++st.io_errors;
            return;
        }
        st.valve_min = std::min(st.valve_min, u);
        st.valve_max = std::max(st.valve_max, u);
        st.valve_sum += u;
        ++st.periods;
        if (lockstep != nullptr) continue;

        next += period_ns;
        clock_gettime(CLOCK_MONOTONIC, &now);
        const long long late = ns_of(now) - next;
        if (late > 0) {
            ++st.late_periods;
            st.max_late_us = std::max(st.max_late_us, static_cast<double>(late) * 1.0e-3);
            if (late > period_ns) next = ns_of(now);  // resynchronise: no burst of catch-up periods
        }
        const timespec deadline = timespec_of(next);
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR && g_stop == 0) {
        }
    }
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    CLI::App app{"bench_emulator: the simulated suspension bench behind a comedi_test device"};
    app.add_option("--rate", o.rate, "Emulator rate (Hz)")->check(CLI::Range(1.0, 100000.0));
    app.add_option("--duration", o.duration, "Run time (s)")->check(CLI::Range(0.0, 86400.0));
    app.add_option("--scenario", o.scenario, "Road: paper-bump (Eq. 48, scale 0.2), paper-sine (Eq. 47), flat");
    app.add_option("--valve-ch", o.valve_ch, "AO channel the controller drives the valve on (read back on AI)")
        ->check(CLI::Range(0u, 31u));
    app.add_option("--accel-ch", o.accel_ch, "AO channel of the acceleration signal (chassis, wheel, road: 0-2)")
        ->check(CLI::Range(3u, 31u));
    app.add_flag("--read-valve", o.read_valve, "Only read the valve channel's loopback code, print it, exit");
    app.add_flag("--lockstep", o.lockstep, "Start each period on the controller's new valve command (see lockstep.hpp)");
    app.add_option("--poll-us", o.poll_us, "Valve read interval while waiting in lock-step (us)")
        ->check(CLI::Range(10.0, 100000.0));
    app.add_option("--m-per-volt", o.m_per_volt, "Scale of the position signals (m/V)")->check(CLI::PositiveNumber);
    app.add_option("--accel-v-per-g", o.accel_v_per_g, "Scale of the acceleration signal (V/g)")
        ->check(CLI::PositiveNumber);
    app.add_option("--sensors", o.sensors, "Sensor realism: none (linear), ideal, bench, stress");
    app.add_option("--device", o.device, "Comedi device");
    app.add_option("--valve-init", o.valve_init, "Write this valve voltage before starting (e.g. u0 = 5)");
    app.add_option("--plant-hz", o.plant_hz, "RK4 step rate (Hz)")->check(CLI::Range(1.0, 1.0e6));
    app.add_option("--rt-priority", o.rt_priority, "SCHED_FIFO priority (0: none)")->check(CLI::Range(0, 99));
    CLI11_PARSE(app, argc, argv);

    try {
        const suspd::vmtest::SensorChannels channels{0, 1, 2, o.accel_ch};
        if (o.read_valve) {
            // Read-only: what the controller left on the valve channel, as raw code and volts.
            BenchIo io(o.device, o.valve_ch, channels);
            lsampl_t code = 0;
            if (!io.read_valve_code(code)) throw std::runtime_error("reading the valve channel failed");
            nlohmann::ordered_json j;
            j["valve_ch"] = o.valve_ch;
            j["code"] = code;
            j["volts"] = io.to_volts(code);
            j["maxdata"] = io.maxdata();
            j["range"] = {io.range().min, io.range().max};
            std::printf("%s\n", j.dump().c_str());
            return 0;
        }
        const Timing tm = timing_of(o);
        const auto road = make_road(o.scenario);
        suspd::sim::Plant plant{suspd::sim::PlantParams{}};
        plant.reset();
        SensorChain sensors(o, plant.params().g, o.rate);
        suspd::control::MetricsAccumulator metrics(1.0 / tm.h, plant.params().xR);
        BenchIo io(o.device, o.valve_ch, channels);
        if (o.valve_init && !io.write_valve(*o.valve_init)) throw std::runtime_error("writing --valve-init failed");
        // At rest the sensors read zero: publish that before the first period.
        if (!io.write_sensors(sensors.volts(plant.state(), plant.outputs())))
            throw std::runtime_error("writing the sensor channels failed");

        struct sigaction sa{};
        sa.sa_handler = on_stop_signal;
        sigaction(SIGINT, &sa, nullptr);
        sigaction(SIGTERM, &sa, nullptr);
        setup_realtime(o.rt_priority);

        RunStats st;
        suspd::vmtest::Lockstep lockstep(tm.period_ns, std::llround(o.poll_us * 1.0e3));
        run(tm, io, plant, *road, sensors, metrics, st, o.lockstep ? &lockstep : nullptr);
        const bool loopback_ok = io.verify_loopback();

        const suspd::control::Metrics m = metrics.result();
        const auto& s = plant.state();
        nlohmann::ordered_json j;
        j["scenario"] = o.scenario;
        j["sensors"] = o.sensors;
        j["rate_hz"] = o.rate;
        j["duration_s"] = o.duration;
        j["metrics_rate_hz"] = 1.0 / tm.h;
        j["periods"] = st.periods;
        j["plant_time_s"] = plant.time();
        j["wall_s"] = st.wall_s;
        j["late_periods"] = st.late_periods;
        j["max_late_us"] = st.max_late_us;
        if (o.lockstep) {
            const auto& ls = lockstep.stats();
            j["lockstep"] = {{"triggered", ls.triggered}, {"fallbacks", ls.fallbacks}, {"polls", ls.polls},
                             {"max_wait_us", ls.max_wait_us}};
        }
        j["stopped_by_signal"] = g_stop != 0;
        j["io_errors"] = st.io_errors;
        j["plant_refused"] = st.refused ? st.refused : "";
        j["loopback_ok"] = loopback_ok;
        j["valve_v_min"] = st.periods ? st.valve_min : 0.0;
        j["valve_v_max"] = st.periods ? st.valve_max : 0.0;
        j["valve_v_mean"] = st.periods ? st.valve_sum / static_cast<double>(st.periods) : 0.0;
        j["metrics"] = {{"peak_acc", m.peak_acc},   {"rms_acc", m.rms_acc},           {"rms_acc_w", m.rms_acc_w},
                        {"peak_x1", m.peak_x1},     {"peak_rsd", m.peak_rsd},         {"peak_rtf", m.peak_rtf},
                        {"sat_frac", m.sat_frac},   {"liftoff_frac", m.liftoff_frac}, {"rejected", metrics.rejected()}};
        j["final"] = {{"x1", s.x1}, {"x3", s.x3}, {"zr", plant.outputs().zr}, {"acc", plant.outputs().acc},
                      {"codes", io.last_codes()}};
        std::printf("%s\n", j.dump().c_str());
        std::fflush(stdout);
        return st.io_errors == 0 && st.refused == nullptr && loopback_ok ? 0 : 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_emulator: %s\n", e.what());
        return 1;
    }
}
