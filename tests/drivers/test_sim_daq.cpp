// SimDaq: determinism, one control period per read, raw codes that round-trip through Units,
// the valve's DAC, map validation, a plant that blows up, and no allocation on the tick.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>

#include "no_alloc.hpp"
#include "sim_run.hpp"

using namespace suspd::drivers;
using suspd::test::Tick;
using Catch::Matchers::Contains;

namespace {
bool same_raw(const RawInputs& a, const RawInputs& b) {
    return a.counter == b.counter && a.ai == b.ai && a.t_ns == b.t_ns;
}
}  // namespace

TEST_CASE("sim: two runs give identical raw streams, and so does a re-open", "[sim_daq]") {
    const SimDaqConfig c = suspd::test::bench_config();  // noise on: the seed must fix it
    const ChannelMap m = suspd::test::bench_map();
    const auto a = suspd::test::run(c, m, 3000);
    const auto b = suspd::test::run(c, m, 3000);
    SimDaq again(c, suspd::test::sine_road());
    suspd::test::run(again, m, 1000);
    const auto r = suspd::test::run(again, m, 3000);  // open() starts the same run again
    REQUIRE(a.size() == 3000);
    int differ_ab = 0, differ_ar = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        differ_ab += !same_raw(a[k].raw, b[k].raw);
        differ_ar += !same_raw(a[k].raw, r[k].raw);
    }
    CHECK(differ_ab == 0);
    CHECK(differ_ar == 0);
    // ... and the run is not trivially constant: the chassis moved.
    CHECK(a[2999].raw.counter[0] != a[0].raw.counter[0]);
}

namespace {
struct SubstepCounter {
    int n = 0;
    double last_t = -1.0;
    double last_v = -1.0;
    static void observe(void* ctx, const suspd::sim::Plant& p, double v) {
        auto* self = static_cast<SubstepCounter*>(ctx);
        ++self->n;
        self->last_t = p.time();
        self->last_v = v;
    }
};
}  // namespace

TEST_CASE("sim: the plant advances exactly one control period per read", "[sim_daq]") {
    SimDaq daq(suspd::test::bench_config(), suspd::test::sine_road());
    SubstepCounter obs;
    daq.set_truth_observer(&SubstepCounter::observe, &obs);
    daq.open(suspd::test::bench_map());
    // N = round(10 kHz / 1 kHz) = 10 substeps of h = 1 ms / 10 = 0.1 ms.
    REQUIRE(daq.substeps_per_tick() == 10);
    RawInputs raw;
    REQUIRE(daq.read(raw) == Status::Ok);  // the first read samples t = 0 without stepping
    CHECK(obs.n == 0);
    CHECK(daq.time() == 0.0);
    CHECK(raw.t_ns == 0);
    for (int k = 1; k <= 500; ++k) {
        daq.write(6.0);
        REQUIRE(daq.read(raw) == Status::Ok);
        REQUIRE(obs.n == 10 * k);
        REQUIRE(daq.time() == Approx(1.0e-3 * k).margin(1e-12));
    }
    CHECK(raw.t_ns == 500000000);  // 0.5 s
    // The observer sees the voltage the plant is driven with: 6 V through the 16-bit DAC,
    // code round((6 + 10) / 20 * 65535) = round(52428) = 52428 -> -10 + 52428 * 20/65535.
    CHECK(obs.last_v == Approx(-10.0 + 52428.0 * 20.0 / 65535.0).epsilon(1e-12));
    CHECK(obs.last_t == Approx(0.5).margin(1e-12));

    // A control rate that does not divide the plant rate: N = round(10000 / 3000) = 3.
    SimDaqConfig c = suspd::test::bench_config();
    c.control_rate_hz = 3000.0;
    SimDaq odd(c, suspd::test::sine_road());
    odd.open(suspd::test::bench_map());
    CHECK(odd.substeps_per_tick() == 3);
    for (int k = 0; k <= 300; ++k) REQUIRE(odd.read(raw) == Status::Ok);
    CHECK(odd.time() == Approx(300.0 / 3000.0).margin(1e-12));  // still one period per read
}

TEST_CASE("sim: raw codes round-trip through Units to within one LSB", "[sim_daq]") {
    SimDaqConfig c = suspd::test::bench_config();
    c.sensors.accel_noise_rms = 0.0;  // DC-coupled and noise-free: volts = acc * 1 V/g
    c.sensors.ac_corner_hz = 0.0;
    const ChannelMap m = suspd::test::bench_map();
    SimDaq daq(c, suspd::test::sine_road());
    daq.open(m);
    Units u(m, daq.ai_slots());
    auto road = suspd::test::sine_road();
    // One LSB of the +-10 V, 16-bit ADC is 20/65535 V: 3.05e-6 m of road at 0.01 m/V and
    // 2.99e-3 m/s^2 of acceleration at 9.81 m/s^2 per V (the model's 1 V/g; the map's gain is
    // 1 / 0.10194 = 9.8097, 3e-5 apart). A counter's floor() loses < 1 count.
    const double lsb = 20.0 / 65535.0;
    double worst_road = 0, worst_acc = 0, worst_x1 = 0, worst_x3 = 0, max_x1 = 0;
    for (int k = 0; k < 4000; ++k) {
        RawInputs raw;
        REQUIRE(daq.read(raw) == Status::Ok);
        const Engineering e = u.convert(raw);
        const auto& p = daq.plant();
        worst_road = std::max(worst_road, std::fabs(e.x_road - road->zr(daq.time())));
        if (k > 0) worst_acc = std::max(worst_acc, std::fabs(e.acc - p.outputs().acc));
        worst_x1 = std::max(worst_x1, std::fabs(e.x_chassis - p.state().x1));
        worst_x3 = std::max(worst_x3, std::fabs(e.x_wheel - p.state().x3));
        max_x1 = std::max(max_x1, std::fabs(p.state().x1));
        daq.write(suspd::test::command(daq.time()));
    }
    CHECK(worst_road <= lsb * 0.01);
    CHECK(worst_acc <= lsb * 9.81);
    CHECK(worst_x1 <= 1.0e-5);
    CHECK(worst_x3 <= 1.0e-5);
    CHECK(max_x1 > 1.0e-3);  // the test moved the chassis by more than 100 counts
    // The slots' polynomial is the ADC's nominal inverse: code 0 -> -10 V, maxdata -> +10 V.
    CHECK(daq.ai_slots().maxdata == 65535u);
    CHECK(daq.ai_slots().to_volts[0].eval(0.0) == Approx(-10.0));
    CHECK(daq.ai_slots().to_volts[0].eval(65535.0) == Approx(10.0));
}

TEST_CASE("sim: direction -1 and an analog chassis position round-trip too", "[sim_daq]") {
    SimDaqConfig c = suspd::test::bench_config();
    ChannelMap m = suspd::test::bench_map();
    m.wheel.counter.direction = -1;
    m.chassis.kind = PositionChannel::Kind::Analog;
    m.chassis.analog = AnalogInput{2, 0, Aref::Diff, 0.005, 0.001};  // 5 mm/V, 1 mm offset
    SimDaq daq(c, suspd::test::sine_road());
    daq.open(m);
    REQUIRE(daq.ai_slots().count == 3);
    Units u(m, daq.ai_slots());
    double worst_x1 = 0, worst_x3 = 0;
    std::uint32_t first_wheel = 0;
    bool wheel_counts_down = false;
    for (int k = 0; k < 2000; ++k) {
        RawInputs raw;
        REQUIRE(daq.read(raw) == Status::Ok);
        const Engineering e = u.convert(raw);
        if (k == 0) first_wheel = raw.counter[1];
        // direction -1: the register runs opposite to x3.
        if (daq.plant().state().x3 > 1.0e-3)
            wheel_counts_down |= static_cast<std::int32_t>(raw.counter[1] - first_wheel) < -100;
        worst_x1 = std::max(worst_x1, std::fabs(e.x_chassis - daq.plant().state().x1));
        worst_x3 = std::max(worst_x3, std::fabs(e.x_wheel - daq.plant().state().x3));
        daq.write(suspd::test::command(daq.time()));
    }
    CHECK(wheel_counts_down);
    CHECK(worst_x3 <= 1.0e-5);
    CHECK(worst_x1 <= 0.005 * 20.0 / 65535.0);  // one LSB at 5 mm/V
}

TEST_CASE("sim: the valve goes through range clamp, slew limit and the 16-bit DAC", "[sim_daq]") {
    ChannelMap m = suspd::test::bench_map();
    SimDaq daq(suspd::test::bench_config(), suspd::test::sine_road());
    CHECK(daq.write(5.0) == Status::NotOpen);
    daq.open(m);
    // Safe 5 V: code round(15/20 * 65535) = round(49151.25) = 49151.
    const double safe_q = -10.0 + 49151.0 * 20.0 / 65535.0;
    CHECK(daq.last_written() == Approx(safe_q).epsilon(1e-12));
    CHECK(daq.valve_applied() == daq.last_written());
    // 0 V: round(32767.5) = 32768 (ties up) -> 20/65535 * 0.5 V.
    REQUIRE(daq.write(0.0) == Status::Ok);
    CHECK(daq.last_written() == Approx(-10.0 + 32768.0 * 20.0 / 65535.0).epsilon(1e-12));
    REQUIRE(daq.write(20.0) == Status::Ok);  // clamped to v_max = 10 V = code 65535
    CHECK(daq.last_written() == 10.0);
    REQUIRE(daq.write(std::numeric_limits<double>::infinity()) == Status::Ok);  // non-finite: safe
    CHECK(daq.last_written() == Approx(safe_q).epsilon(1e-12));

    m.valve.slew_v_per_s = 100.0;  // 0.1 V per 1 kHz tick
    daq.open(m);
    REQUIRE(daq.write(10.0) == Status::Ok);
    CHECK(daq.last_written() == Approx(safe_q + 0.1).margin(20.0 / 65535.0));
    REQUIRE(daq.write(0.0) == Status::Ok);  // the step is from what the DAC put out
    CHECK(daq.last_written() == Approx(safe_q).margin(20.0 / 65535.0));
    REQUIRE(daq.safe() == Status::Ok);  // not slew-limited
    CHECK(daq.last_written() == Approx(safe_q).epsilon(1e-12));
    daq.close();
    CHECK(daq.write(5.0) == Status::NotOpen);
}

TEST_CASE("sim: open validates the map and the fault script", "[sim_daq]") {
    SimDaqConfig c = suspd::test::bench_config();
    ChannelMap m = suspd::test::bench_map();
    m.road.kind = PositionChannel::Kind::Counter;
    m.road.counter = CounterInput{1, 4, 12, -1, 1.0e-5, 1};
    SimDaq daq(c, suspd::test::sine_road());
    CHECK_THROWS_WITH(daq.open(m), Contains("road position needs counter number 3"));
    RawInputs raw;
    CHECK(daq.read(raw) == Status::NotOpen);

    c.faults.push_back(Fault{Fault::Kind::CounterJump, Signal::Accel, 0.1, 0.1, 5.0});
    SimDaq bad(c, suspd::test::sine_road());
    CHECK_THROWS_WITH(bad.open(suspd::test::bench_map()), Contains("fault 0 (counter_jump): needs a counter signal"));
    CHECK_THROWS_AS(SimDaq(suspd::test::bench_config(), nullptr), DaqError);
    SimDaqConfig slow = suspd::test::bench_config();
    slow.plant_rate_hz = 100.0;  // slower than the control rate
    CHECK_THROWS_AS(SimDaq(slow, suspd::test::sine_road()), DaqError);
}

namespace {
// A road that turns to NaN at t >= 0.0505 s (mid-tick): the plant cannot step through it.
struct PoisonRoad final : suspd::sim::Road {
    double zr(double t) const noexcept override {
        return t >= 0.0505 ? std::numeric_limits<double>::quiet_NaN() : 0.0;
    }
};
}  // namespace

TEST_CASE("sim: a plant that blows up makes read() return ReadError for good", "[sim_daq]") {
    SimDaq daq(suspd::test::bench_config(), std::make_shared<PoisonRoad>());
    daq.open(suspd::test::bench_map());
    RawInputs raw;
    int ok = 0;
    Status st = Status::Ok;
    for (int k = 0; k < 200 && st == Status::Ok; ++k) {
        st = daq.read(raw);
        ok += st == Status::Ok;
        daq.write(5.0);
    }
    // Reads at t = 0 .. 0.050 s succeed (51 of them); the period (0.050, 0.051] holds an RK4
    // node at or past 0.0505 s, so the 52nd read fails.
    CHECK(ok == 51);
    CHECK(st == Status::ReadError);
    CHECK_FALSE(daq.plant_ok());
    REQUIRE(daq.nonfinite_state() != nullptr);
    CHECK(std::strlen(daq.nonfinite_state()) > 0);
    CHECK(daq.read(raw) == Status::ReadError);
    CHECK(daq.read(raw) == Status::ReadError);
    CHECK(std::isfinite(daq.plant().state().x1));  // nothing non-finite was committed
}

namespace {
struct NoSleep {
    static void sleep(void*, double) {}
};
}  // namespace

TEST_CASE("sim: read, convert, write and safe do not allocate", "[sim_daq][rt]") {
    SimDaqConfig c = suspd::test::bench_config();
    // Exercise the fault paths as well.
    c.faults = {Fault{Fault::Kind::NoiseBurst, Signal::Road, 0.5, 1.0, 1e-3},
                Fault{Fault::Kind::Stuck, Signal::Accel, 1.0, 0.5, 0.0},
                Fault{Fault::Kind::CounterJump, Signal::Wheel, 2.0, 0.0, 100.0},
                Fault{Fault::Kind::ValveStuck, Signal::Chassis, 3.0, 0.5, 0.0},
                Fault{Fault::Kind::LateTick, Signal::Chassis, 4.0, 0.5, 0.01}};
    const ChannelMap m = suspd::test::bench_map();
    SimDaq daq(c, suspd::test::sine_road());
    daq.set_sleeper(&NoSleep::sleep, nullptr);
    daq.open(m);
    Units u(m, daq.ai_slots());
    RawInputs raw;
    double sum = 0.0;
    int ok = 0;
    suspd::test::NoAllocScope guard;
    for (int k = 0; k < 5000; ++k) {
        ok += daq.read(raw) == Status::Ok;
        sum += u.convert(raw).x_chassis;
        daq.write(suspd::test::command(daq.time()));
        if (k % 1000 == 0) daq.safe();
    }
    REQUIRE(guard.allocations() == 0);
    CHECK(ok == 5000);
    CHECK(std::isfinite(sum));
}

TEST_CASE("sim: through the Daq interface, no warnings, and valve_clamped follows the stage", "[sim_daq]") {
    SimDaq daq(suspd::test::bench_config(), suspd::test::sine_road());
    daq.open(suspd::test::bench_map());
    const Daq& d = daq;
    CHECK(d.warnings().empty());
    CHECK(d.last_errno() == 0);
    REQUIRE(daq.write(11.0) == Status::Ok);
    CHECK(d.valve_clamped());
    CHECK(daq.last_written() == 10.0);
    REQUIRE(daq.write(5.0) == Status::Ok);
    CHECK_FALSE(d.valve_clamped());
    REQUIRE(daq.write(-1.0) == Status::Ok);
    CHECK(d.valve_clamped());
    REQUIRE(daq.safe() == Status::Ok);
    CHECK_FALSE(d.valve_clamped());
    CHECK(daq.valve_stage().safe_v() == 5.0);
}
