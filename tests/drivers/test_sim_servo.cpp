// SimDaq with the road servo: the plate follows write_outputs() through the card's limits,
// the AO's DAC and the servo model (second-order lag), the road encoder measures it, and the
// plant rides on it exactly as a reference integration does.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numbers>

#include "no_alloc.hpp"
#include "sim_run.hpp"
#include "suspd/sim/servo.hpp"

using namespace suspd::drivers;

namespace {

constexpr double kPi = std::numbers::pi;

// The bench map with the servo on AO 1: 100 V/m, 0 V at rest, 0.04 m of stroke.
ChannelMap servo_map() {
    ChannelMap m = suspd::test::bench_map();
    m.road_servo.enabled = true;
    m.road_servo.channel = 1;
    m.road_servo.volts_per_m = 100.0;
    m.road_servo.offset_v = 0.0;
    m.road_servo.stroke_m = 0.04;
    return m;
}

SimDaqConfig servo_config(double bandwidth_hz = 10.0, double damping = 0.7) {
    SimDaqConfig c = suspd::test::bench_config();
    c.servo = suspd::sim::ServoParams{bandwidth_hz, damping};
    return c;
}

// One metre of road on the bench map's road channel (AI 0, 0.01 m/V, 16 bits over +-10 V).
constexpr double kRoadLsb = 0.01 * 20.0 / 65535.0;  // m per ADC code

// The valve command of these tests: 5 V with a 0.5 V, 3 Hz wobble (it moves the chassis).
double valve_cmd(double t) { return 5.0 + 0.5 * std::sin(2.0 * kPi * 3.0 * t); }

}  // namespace

TEST_CASE("sim servo: a sine command comes back on the road encoder with the second-order lag's gain and phase",
          "[sim_daq][servo]") {
    const double fb = 10.0, zeta = 0.7;  // the servo
    const double f = 8.0, A = 0.01;      // the command: 0.01 m (the paper's Section 5 amplitude) at 8 Hz
    SimDaq daq(servo_config(fb, zeta), suspd::test::sine_road());
    const ChannelMap m = servo_map();
    daq.open(m);
    REQUIRE(daq.has_road_servo());
    Units u(m, daq.ai_slots());
    const double w = 2.0 * kPi * f;
    // Least squares on sin and cos over 2 s .. 5 s (24 whole periods of 1 kHz samples, after the
    // transient has decayed by e^{-zeta wn 2 s} = e^{-88}): x = a sin wt + b cos wt + c.
    double sa = 0.0, sb = 0.0, sc = 0.0;
    int n = 0;
    double worst_truth = 0.0;
    for (int k = 0; k < 5000; ++k) {
        RawInputs raw;
        REQUIRE(daq.read(raw) == Status::Ok);
        const double t = daq.time();
        const double x = u.convert(raw).x_road;
        // The encoder reads the plate, and the plate is what the plant rides on.
        worst_truth = std::max(worst_truth, std::fabs(x - daq.servo().zr(t)));
        if (k > 0) REQUIRE(daq.plant().outputs().zr == daq.servo().zr(t));
        if (t >= 2.0 - 1e-9) {
            sa += x * std::sin(w * t);
            sb += x * std::cos(w * t);
            sc += x;
            ++n;
        }
        REQUIRE(daq.write_outputs(valve_cmd(t), A * std::sin(w * t)) == Status::Ok);
    }
    REQUIRE(n == 3000);
    const double a = 2.0 * sa / n, b = 2.0 * sb / n;
    const double gain = std::hypot(a, b) / A, phase = std::atan2(b, a);

    // H(jw) = wn^2 / (wn^2 - w^2 + 2j zeta wn w): at u = f/fb = 0.8, |H| = 1/sqrt(0.36^2 + 1.12^2)
    // = 0.84999, arg H = -atan2(1.12, 0.36) = -1.25934 rad. The command is held for a tick (the
    // DAC's zero-order hold): its fundamental is the sine delayed by T/2 (-0.02513 rad) and
    // scaled by sinc(w T/2) (1 - 1.1e-4).
    const double uu = f / fb, T = 1e-3;
    const double H = 1.0 / std::hypot(1.0 - uu * uu, 2.0 * zeta * uu);
    const double zoh = std::sin(w * T / 2.0) / (w * T / 2.0);
    CHECK(H == Approx(0.84999).epsilon(1e-4));
    INFO("gain " << std::setprecision(8) << gain << " (expected " << H * zoh << "), phase " << phase
                 << " rad (expected " << -std::atan2(2.0 * zeta * uu, 1.0 - uu * uu) - w * T / 2.0 << ")");
    // To the ADC's and DAC's quantisation (3 um steps against 8.5 mm): measured 2e-5 and 2e-6 rad off.
    CHECK(gain == Approx(H * zoh).epsilon(2e-4));
    CHECK(phase == Approx(-std::atan2(2.0 * zeta * uu, 1.0 - uu * uu) - w * T / 2.0).margin(1e-4));
    CHECK(std::fabs(sc / n) < 2.0 * kRoadLsb);  // no offset: the rest code is 0 m
    CHECK(worst_truth <= 0.5 * kRoadLsb + 1e-12);  // the encoder's quantisation, nothing more
}

TEST_CASE("sim servo: without a command the road stays at rest, whatever road the SimDaq was given", "[sim_daq][servo]") {
    SimDaq daq(servo_config(), suspd::test::sine_road());  // 0.02 m sin(pi t), unused
    const ChannelMap m = servo_map();
    daq.open(m);
    Units u(m, daq.ai_slots());
    double worst = 0.0;
    for (int k = 0; k < 2000; ++k) {
        RawInputs raw;
        REQUIRE(daq.read(raw) == Status::Ok);
        worst = std::max(worst, std::fabs(u.convert(raw).x_road));
        REQUIRE(daq.plant().outputs().zr == 0.0);
        // write() moves the valve only; write_outputs(v, 0) commands the rest position.
        if (k % 2 == 0) REQUIRE(daq.write(valve_cmd(daq.time())) == Status::Ok);
        else REQUIRE(daq.write_outputs(valve_cmd(daq.time()), 0.0) == Status::Ok);
    }
    CHECK(worst <= 0.5 * kRoadLsb + 1e-12);  // 0 m reads as 0 V, code 32768: half an LSB
    CHECK(daq.servo().zr(daq.time()) == 0.0);
    CHECK(daq.last_road() == 0.0);
    CHECK(std::fabs(daq.plant().state().x1) > 1e-4);  // the valve did move the chassis
}

TEST_CASE("sim servo: the card's limits and the AO's DAC come before the servo", "[sim_daq][servo]") {
    SimDaq daq(servo_config(), suspd::test::sine_road());
    CHECK(daq.write_outputs(5.0, 0.01) == Status::NotOpen);
    daq.open(servo_map());
    const Daq& d = daq;
    CHECK(d.has_road_servo());
    CHECK(d.last_road() == 0.0);
    // 0.01 m -> 1 V -> code round(11/20 * 65535 = 36044.25) = 36044; the rest, 0 V, is code
    // round(32767.5) = 32768 (ties up): 3276 codes of 20/65535 V, at 100 V/m.
    REQUIRE(daq.write_outputs(5.0, 0.01) == Status::Ok);
    const double q10 = 3276.0 * 20.0 / 65535.0 / 100.0;  // 0.0099977 m
    CHECK(daq.servo().last_command() == Approx(q10).epsilon(1e-12));
    CHECK(d.last_road() == 0.01);
    // Beyond the stroke: clamped to 0.04 m (4 V = 13107 codes exactly).
    REQUIRE(daq.write_outputs(5.0, 0.5) == Status::Ok);
    CHECK(d.last_road() == 0.04);
    CHECK(daq.road_stage().clamped());
    CHECK(daq.servo().last_command() == Approx(0.04).epsilon(1e-12));
    REQUIRE(daq.write_outputs(5.0, -0.5) == Status::Ok);
    CHECK(d.last_road() == -0.04);
    // A non-finite command holds the last one; the valve still goes to safe for its own.
    REQUIRE(daq.write_outputs(5.0, 0.01) == Status::Ok);
    REQUIRE(daq.write_outputs(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()) ==
            Status::Ok);
    CHECK(d.last_road() == 0.01);
    CHECK(daq.servo().last_command() == Approx(q10).epsilon(1e-12));
    CHECK(daq.last_written() == Approx(-10.0 + 49151.0 * 20.0 / 65535.0).epsilon(1e-12));  // safe 5 V
    // safe() leaves the road alone.
    REQUIRE(daq.safe() == Status::Ok);
    CHECK(daq.servo().last_command() == Approx(q10).epsilon(1e-12));

    // open() puts the servo back at rest.
    RawInputs raw;
    REQUIRE(daq.read(raw) == Status::Ok);
    REQUIRE(daq.read(raw) == Status::Ok);
    daq.open(servo_map());
    CHECK(d.last_road() == 0.0);
    CHECK(daq.servo().last_command() == 0.0);
    CHECK(daq.servo().zr(0.0) == 0.0);
    CHECK(daq.servo().zr_dot(0.0) == 0.0);

    // Without a servo in the map the road is the given one, and write_outputs is write.
    daq.open(suspd::test::bench_map());
    CHECK_FALSE(d.has_road_servo());
    REQUIRE(daq.write_outputs(5.0, 0.03) == Status::Ok);
    CHECK(d.last_road() == 0.0);
    CHECK(daq.servo().last_command() == 0.0);
    for (int k = 0; k < 501; ++k) REQUIRE(daq.read(raw) == Status::Ok);
    CHECK(daq.plant().outputs().zr == Approx(0.02 * std::sin(kPi * 0.5)).epsilon(1e-9));  // the sine road at 0.5 s
}

namespace {
// Forwards to a servo, but as a different object each step (two of them, alternating), so
// the plant can never reuse its zr at the step's start: everything is evaluated afresh.
struct Proxy final : suspd::sim::Road {
    const suspd::sim::ServoRoad* s = nullptr;
    double zr(double t) const noexcept override { return s->zr(t); }
};

// The road command of the chassis test: a 0.01 m half-sine bump of 0.3 s at 0.3 s, then a
// 0.004 m sine at 2 Hz (gentle enough that the tyre never lifts off, which RK4 would not
// resolve to its order).
double profile(double t) {
    if (t < 0.3) return 0.0;
    if (t < 0.6) return 0.01 * std::sin(kPi * (t - 0.3) / 0.3);
    return 0.004 * std::sin(2.0 * kPi * 2.0 * (t - 0.6));
}
}  // namespace

TEST_CASE("sim servo: the chassis rides on the servo's plate as a reference integration does", "[sim_daq][servo]") {
    SimDaqConfig c = servo_config(6.0, 0.6);
    c.sensors = suspd::sim::sensor_level(suspd::sim::SensorLevel::Ideal);
    SimDaq daq(c, suspd::test::sine_road());
    daq.open(servo_map());
    const int N = daq.substeps_per_tick();
    const double h = daq.period() / N;

    // The reference: the same plant and servo, commanded with what the SimDaq handed its
    // servo, stepped through alternating proxies (no zr reuse); and, independently, the same
    // run with ten times the plant rate.
    suspd::sim::Plant ref(c.plant);
    suspd::sim::ServoRoad servo(c.servo);
    servo.reset();
    Proxy p[2];
    p[0].s = p[1].s = &servo;
    SimDaqConfig fine_c = c;
    fine_c.plant_rate_hz = 10.0 * c.plant_rate_hz;
    SimDaq fine(fine_c, suspd::test::sine_road());
    fine.open(servo_map());

    double worst_ref = 0.0, worst_fine = 0.0, peak = 0.0, peak_road = 0.0;
    int liftoff = 0;
    RawInputs raw;
    int step = 0;
    for (int k = 0; k < 1500; ++k) {
        REQUIRE(daq.read(raw) == Status::Ok);
        REQUIRE(fine.read(raw) == Status::Ok);
        if (k > 0) {
            for (int i = 0; i < N; ++i) REQUIRE(ref.step(daq.valve_applied(), h, p[step++ % 2]));
        }
        const double t = daq.time();
        REQUIRE(ref.time() == Approx(t).margin(1e-12));
        worst_ref = std::max(worst_ref, std::fabs(ref.state().x1 - daq.plant().state().x1));
        worst_ref = std::max(worst_ref, std::fabs(ref.state().x3 - daq.plant().state().x3));
        worst_fine = std::max(worst_fine, std::fabs(fine.plant().state().x1 - daq.plant().state().x1));
        peak = std::max(peak, std::fabs(daq.plant().state().x1));
        peak_road = std::max(peak_road, std::fabs(daq.plant().outputs().zr));
        liftoff += daq.plant().outputs().liftoff;
        const double v = valve_cmd(t), r = profile(t);
        REQUIRE(daq.write_outputs(v, r) == Status::Ok);
        REQUIRE(fine.write_outputs(v, r) == Status::Ok);
        servo.command(t, daq.servo().last_command());
    }
    INFO("peak x1 " << peak << " m, peak road " << peak_road << " m; against the reference " << worst_ref
                    << " m, against 100 kHz " << worst_fine << " m");
    REQUIRE(peak > 1e-3);        // the chassis moved ...
    REQUIRE(peak_road > 5e-3);   // ... and so did the plate
    REQUIRE(liftoff == 0);
    CHECK(worst_ref < 1e-12);    // reusing zr(t) across a command is exact: rounding only
    // RK4 at 10 kHz against 100 kHz: 1e-12 m when each step sees the plate's exact motion (a
    // road held at its value at the start of each step is off by 1.5e-5 m here).
    CHECK(worst_fine < 1e-10);
}

TEST_CASE("sim servo: without a servo in the map write_outputs changes nothing, bit for bit", "[sim_daq][servo]") {
    const SimDaqConfig c = suspd::test::bench_config();
    const ChannelMap m = suspd::test::bench_map();
    SimDaq a(c, suspd::test::sine_road()), b(c, suspd::test::sine_road());
    a.open(m);
    b.open(m);
    int differ = 0;
    for (int k = 0; k < 2000; ++k) {
        RawInputs ra, rb;
        REQUIRE(a.read(ra) == Status::Ok);
        REQUIRE(b.read(rb) == Status::Ok);
        differ += !(ra.counter == rb.counter && ra.ai == rb.ai && ra.t_ns == rb.t_ns);
        const double v = suspd::test::command(a.time());
        a.write(v);
        b.write_outputs(v, 0.01 * std::sin(10.0 * a.time()));
    }
    CHECK(differ == 0);
    CHECK(a.plant().state().x1 == b.plant().state().x1);
}

TEST_CASE("sim servo: read, convert and write_outputs do not allocate", "[sim_daq][servo][rt]") {
    const ChannelMap m = servo_map();
    SimDaq daq(servo_config(), suspd::test::sine_road());
    daq.open(m);
    Units u(m, daq.ai_slots());
    RawInputs raw;
    double sum = 0.0;
    int ok = 0;
    suspd::test::NoAllocScope guard;
    for (int k = 0; k < 3000; ++k) {
        ok += daq.read(raw) == Status::Ok;
        sum += u.convert(raw).x_road;
        ok += daq.write_outputs(5.0, 0.01 * std::sin(6.0 * daq.time())) == Status::Ok;
    }
    REQUIRE(guard.allocations() == 0);
    CHECK(ok == 6000);
    CHECK(std::isfinite(sum));
}

TEST_CASE("sim servo: a servo_stall fault stops the plate where it is while the command goes on",
          "[sim_daq][servo][faults]") {
    SimDaqConfig c = servo_config();
    Fault stall;
    stall.kind = Fault::Kind::ServoStall;
    stall.start = 1.125;  // 0.01 sin(2 pi t) is at 0.0071 m there, moving at 0.044 m/s
    stall.duration = 10.0;
    c.faults.push_back(stall);
    SimDaq daq(c, suspd::test::sine_road());
    daq.open(servo_map());
    RawInputs raw;
    double at_stall = 0.0;
    for (int k = 0; k < 3000; ++k) {
        REQUIRE(daq.read(raw) == Status::Ok);
        const double t = daq.time();
        if (k == 1125) at_stall = daq.servo().zr(t);
        REQUIRE(daq.write_outputs(5.0, 0.01 * std::sin(2.0 * kPi * t)) == Status::Ok);
    }
    // It stops within a few ms of where it stalled, well away from rest.
    const double end = daq.servo().zr(daq.time());
    REQUIRE(std::fabs(end - at_stall) < 5e-4);
    REQUIRE(std::fabs(daq.servo().zr_dot(daq.time())) < 1e-6);
    REQUIRE(std::fabs(end) > 0.005);
    REQUIRE(std::fabs(daq.last_road()) < 1e-3);  // the command moved on (0.01 sin 6 pi at 3 s)

    // Without a road servo the fault makes no sense: refused by name.
    const std::string why = check_faults(c.faults, suspd::test::bench_map());
    REQUIRE_THAT(why, Catch::Contains("servo_stall") && Catch::Contains("road servo"));
}
