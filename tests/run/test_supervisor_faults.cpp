// Each supervisor fault, injected through the simulated DAQ: FAULT and the safe voltage
// in the same tick, the cause recorded (issue: the real-time daemon).
#include <catch2/catch.hpp>

#include "suspd/config/scenario.hpp"
#include "suspd/config/sim_bench.hpp"
#include "suspd/realtime/pipeline.hpp"
#include "suspd/offline/sim_run.hpp"

using namespace suspd;
using daemon::FaultCause;
using daemon::LoopState;
using Kind = drivers::Fault::Kind;

namespace {

struct Rig {
    config::Scenario sc;
    drivers::ChannelMap map;
    std::unique_ptr<drivers::SimDaq> daq;
    std::unique_ptr<daemon::Pipeline> pipe;
    daemon::Tick* tick = nullptr;
    control::Controller* ctrl = nullptr;

    Rig(std::vector<drivers::Fault> faults, config::SupervisorLimits lim, const std::string& level = "bench") {
        config::ScenarioOptions o;
        o.sets = {{"sensors.level", level}};
        sc = config::load_scenario("paper-bump", o);
        drivers::SimDaqConfig dc = config::sim_daq_config(sc, sc.control_rate_hz);
        dc.faults = std::move(faults);
        daq = std::make_unique<drivers::SimDaq>(dc, config::make_road(sc.road));
        map = config::sim_channel_map(sc);
        map.zero_samples = 50;
        daq->open(map);
        daemon::PipelineSpec spec = daemon::pipeline_spec(sc, control::ControllerKind::SmcNdob);
        spec.zero = true;
        spec.supervisor = lim;
        spec.supervisor.rattle_space = sc.plant.xR;
        pipe = std::make_unique<daemon::Pipeline>(*daq, map, spec);
        tick = &pipe->tick();
        ctrl = pipe->controller(control::ControllerKind::SmcNdob);
    }

    // Runs until the first FAULT tick (or n ticks); returns that tick's record.
    daemon::TickRecord run_until_fault(std::uint64_t n) {
        for (std::uint64_t k = 0; k < n; ++k) {
            const daemon::TickRecord& r = tick->run(k, 0, 0);
            if (k == 60) REQUIRE(tick->arm(ctrl));
            if (r.state == LoopState::Fault) return r;
        }
        return tick->record();
    }
};

drivers::Fault fault(Kind k, drivers::Signal s, double start, double duration, double magnitude = 0) {
    drivers::Fault f{};
    f.kind = k;
    f.signal = s;
    f.start = start;
    f.duration = duration;
    f.magnitude = magnitude;
    return f;
}

constexpr double kSafe = 5.0;  // sim map: the safe voltage is the bias u0

void check_fault_tick(const daemon::TickRecord& r, FaultCause cause, double t_fault) {
    INFO("fault at tick " << r.tick << ", cause " << daemon::to_string(r.fault));
    CHECK(r.state == LoopState::Fault);
    CHECK(r.fault == cause);
    // The very tick that saw it wrote the safe voltage (DAC-quantised: within one LSB).
    CHECK(r.u_out == Approx(kSafe).margin(20.0 / 65535));
    // and it happened when the fault began (1 kHz ticks), not later
    CHECK(static_cast<double>(r.tick) * 1e-3 == Approx(t_fault).margin(0.0015));
}

}  // namespace

TEST_CASE("a NaN code from the ADC faults at once: non_finite") {
    Rig rig({fault(Kind::NanCode, drivers::Signal::Accel, 1.0, 0.5)}, {});
    check_fault_tick(rig.run_until_fault(3000), FaultCause::NonFinite, 1.0);
}

TEST_CASE("a code at the converter's rail faults: out_of_range") {
    Rig rig({fault(Kind::OutOfRange, drivers::Signal::Road, 1.2, 0.5)}, {});
    check_fault_tick(rig.run_until_fault(3000), FaultCause::OutOfRange, 1.2);
}

TEST_CASE("a read error faults: daq_error") {
    Rig rig({fault(Kind::ReadError, drivers::Signal::Accel, 0.8, 0.1)}, {});
    check_fault_tick(rig.run_until_fault(3000), FaultCause::DaqError, 0.8);
}

TEST_CASE("a stuck accelerometer faults after stuck_s: stuck_sensor") {
    config::SupervisorLimits lim;
    lim.stuck_s = 0.2;  // 200 ticks at 1 kHz
    Rig rig({fault(Kind::Stuck, drivers::Signal::Accel, 1.0, 2.0)}, lim);
    // The code repeats from t = 1.0 s; the 200th repeat is at 1.2 s.
    check_fault_tick(rig.run_until_fault(4000), FaultCause::StuckSensor, 1.2);
}

TEST_CASE("a counter jump of 2 cm faults: deflection beyond 0.9 xR is impossible, position jump is caught") {
    // 2000 counts x 1e-5 m = 0.02 m added to the wheel: |zs - zu| jumps by 0.02 m on top
    // of the ride; with the limit at 0.25 xR = 0.01 m the jump trips it in the same tick.
    config::SupervisorLimits lim;
    lim.deflection_frac = 0.25;
    Rig rig({fault(Kind::CounterJump, drivers::Signal::Wheel, 1.5, 0.1, 2000)}, lim);
    check_fault_tick(rig.run_until_fault(3000), FaultCause::Deflection, 1.5);
}

TEST_CASE("a noise burst on the accelerometer faults: acceleration") {
    config::SupervisorLimits lim;
    lim.acc_limit = 20.0;
    // 50 m/s^2 RMS noise: the first sample beyond 20 m/s^2 comes within a few ticks.
    Rig rig({fault(Kind::NoiseBurst, drivers::Signal::Accel, 1.0, 0.5, 50.0)}, lim);
    const auto r = rig.run_until_fault(3000);
    CHECK(r.state == LoopState::Fault);
    CHECK(r.fault == FaultCause::Acceleration);
    CHECK(r.u_out == Approx(kSafe).margin(20.0 / 65535));
    CHECK(static_cast<double>(r.tick) * 1e-3 >= 1.0);
    CHECK(static_cast<double>(r.tick) * 1e-3 < 1.02);
}

TEST_CASE("consecutive overruns fault: overruns") {
    config::SupervisorLimits lim;
    lim.max_consecutive_overruns = 3;
    Rig rig({}, lim);
    for (std::uint64_t k = 0; k < 100; ++k) {
        rig.tick->run(k, 0, 0);
        if (k == 60) REQUIRE(rig.tick->arm(rig.ctrl));
    }
    CHECK(rig.tick->run(100, 0, 2).state == LoopState::Armed);  // two in a row: tolerated
    const auto& r = rig.tick->run(101, 0, 3);
    check_fault_tick(r, FaultCause::Overruns, 0.101);
}

TEST_CASE("a valve saturated too long faults: valve_saturated") {
    config::SupervisorLimits lim;
    lim.max_saturated_s = 0.05;  // 50 ticks at 1 kHz
    lim.acc_limit = 1e6;  // the chatter shakes the chassis: judge saturation alone here
    lim.deflection_frac = 2.0;
    // eta = 2000 m/s^2 through sign switching saturates the valve every tick.
    Rig rig({}, lim, "ideal");
    control::Gains g = rig.sc.gains;
    g.eta = 2000;
    g.switching = control::SwitchingKind::Sign;
    rig.ctrl->set_gains(g);
    const auto r = rig.run_until_fault(3000);
    CHECK(r.fault == FaultCause::ValveSaturated);
    CHECK(r.u_out == Approx(kSafe).margin(20.0 / 65535));
    // armed at tick 60, then 50 saturated ticks
    CHECK(r.tick == Approx(110).margin(2));
}

TEST_CASE("FAULT is latched until reset, and reset returns to IDLE with the safe voltage") {
    Rig rig({fault(Kind::ReadError, drivers::Signal::Accel, 0.5, 0.01)}, {});
    const auto r = rig.run_until_fault(2000);
    REQUIRE(r.state == LoopState::Fault);
    // The read error is long over: still FAULT, still safe.
    for (std::uint64_t k = r.tick + 1; k < r.tick + 200; ++k) {
        const auto& x = rig.tick->run(k, 0, 0);
        CHECK(x.state == LoopState::Fault);
    }
    CHECK_FALSE(rig.tick->arm(nullptr));
    REQUIRE(rig.tick->reset_fault());
    const auto& idle = rig.tick->run(r.tick + 200, 0, 0);
    CHECK(idle.state == LoopState::Idle);
    CHECK(idle.u_out == Approx(kSafe).margin(20.0 / 65535));
    CHECK(rig.tick->arm(nullptr));
}

TEST_CASE("a gap beyond max_gap_s while ARMED faults at once: stall") {
    config::SupervisorLimits lim;  // max_gap_s = 0.005 s: 5 periods at 1 kHz
    Rig rig({}, lim);
    for (std::uint64_t k = 0; k < 100; ++k) {
        rig.tick->run(k, 0, 0);
        if (k == 60) REQUIRE(rig.tick->arm(rig.ctrl));
    }
    // 3 slots missed: 4 periods between two ticks, tolerated.
    CHECK(rig.tick->run(100, 0, 1, 3).state == LoopState::Armed);
    // The process was frozen for 1.5 s (SIGSTOP): the valve held one voltage meanwhile and
    // the observer's state is stale. FAULT and the safe voltage in that very tick.
    const auto& r = rig.tick->run(101, 0, 1, 1500);
    CHECK(r.missed == 1500);
    check_fault_tick(r, FaultCause::Stall, 0.101);
}

TEST_CASE("a long gap while IDLE does not fault, the estimator starts afresh and arming works") {
    Rig rig({}, {});
    for (std::uint64_t k = 0; k < 100; ++k) rig.tick->run(k, 0, 0);
    const auto& r = rig.tick->run(100, 0, 1, 1500);
    CHECK(r.state == LoopState::Idle);
    CHECK(r.fault == FaultCause::None);
    rig.tick->run(101, 0, 0);
    CHECK(rig.tick->arm(rig.ctrl));
}

TEST_CASE("supervisor durations are seconds: the same limit at 1 kHz and 4 kHz") {
    config::SupervisorLimits lim;
    lim.max_gap_s = 0.01;
    daemon::Supervisor at1k(lim, 1000.0), at4k(lim, 4000.0);
    // 10 ms is 10 periods at 1 kHz (9 missed slots), 40 periods at 4 kHz (39 missed).
    CHECK_FALSE(at1k.long_gap(8));
    CHECK(at1k.long_gap(9));
    CHECK_FALSE(at4k.long_gap(38));
    CHECK(at4k.long_gap(39));
    CHECK(at4k.check_gap(39, true) == FaultCause::Stall);
    CHECK(at4k.check_gap(39, false) == FaultCause::None);
}
