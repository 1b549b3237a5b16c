// Whole experiments on the simulated bench (suspd experiment --backend sim): the marks, the
// road command's limits at every tick (ramp in, window, a stop in the middle, a FAULT), the
// valve safe whenever the loop is not armed, and the road home at the end.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "experiment_rig.hpp"
#include "suspd/offline/report_files.hpp"
#include "suspd/realtime/experiment_sequencer.hpp"
#include "suspd/realtime/road_shaper.hpp"
#include "suspd/service/backend.hpp"

using namespace suspd;
using daemon::LoopState;
using daemon::MarkKind;

namespace {

std::string temp_path(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("suspd-exp-" + std::to_string(::getpid()) + "-" + name)).string();
}

struct TempFile {
    std::string path;
    explicit TempFile(const std::string& name) : path(temp_path(name)) { std::filesystem::remove(path); }
    ~TempFile() {
        std::error_code ec;
        std::filesystem::remove(path, ec);
        for (const char* ext : {".report.txt", ".report.json", ".report.png"})
            std::filesystem::remove(daemon::report_base_path(path) + ext, ec);
    }
};

// The road command of every tick against the servo's limits: the stroke, the velocity and
// the acceleration (finite differences of what was written, tick by tick).
void require_road_limits(const test::Run& r, const drivers::RoadServoChannel& s, double rate) {
    const double dt = 1.0 / rate;
    double p1 = 0.0, v1 = 0.0;
    for (std::size_t k = 0; k < r.ticks.size(); ++k) {
        const double p = r.ticks[k].road_cmd;
        const double v = (p - p1) / dt;
        INFO("tick " << r.ticks[k].tick << " road_cmd " << p << " velocity " << v << " previous " << v1);
        REQUIRE(std::fabs(p) <= s.stroke_m);
        REQUIRE(std::fabs(v) <= s.max_velocity * (1 + 1e-9));
        REQUIRE(std::fabs(v - v1) <= s.max_acceleration * dt * (1 + 1e-6) + 1e-12);
        p1 = p;
        v1 = v;
    }
}

// Out of ARMED the valve holds its safe voltage: every tick not armed writes it.
void require_safe_unless_armed(const test::Run& r, double safe_v) {
    for (const daemon::TickRecord& t : r.ticks) {
        if (t.state == LoopState::Armed) continue;
        INFO("tick " << t.tick << " state " << static_cast<int>(t.state));
        REQUIRE(std::fabs(t.u_out - safe_v) < 1e-3);  // the DAC's quantisation of the safe voltage
    }
}

std::uint64_t mark_tick(const test::Run& r, MarkKind k, int n) {
    for (std::size_t i = 0; i < r.marks.size(); ++i)
        if (r.marks[i].kind == k && (n == 0 || r.marks[i].n == n)) return r.mark_ticks[i];
    FAIL("no such mark");
    return 0;
}

}  // namespace

TEST_CASE("experiment: the marks come in order, each window lasts its duration, the road stays inside its limits") {
    const config::DaemonConfig cfg = test::sim_config();
    const config::ExperimentSpec spec = config::load_experiment(test::source("tests/experiment/data/short-sine.yaml"));
    TempFile rec("marks.rec");
    const test::Run r = test::run(cfg, spec, rec.path);

    REQUIRE(std::string(r.result.end.end_reason) == "done");
    const std::vector<MarkKind> want{MarkKind::ExperimentStart, MarkKind::SegmentStart, MarkKind::WindowStart,
                                     MarkKind::WindowEnd,       MarkKind::SegmentEnd,   MarkKind::SegmentStart,
                                     MarkKind::WindowStart,     MarkKind::WindowEnd,    MarkKind::SegmentEnd,
                                     MarkKind::ExperimentEnd};
    REQUIRE(r.marks.size() == want.size());
    for (std::size_t i = 0; i < want.size(); ++i) REQUIRE(r.marks[i].kind == want[i]);
    REQUIRE(r.marks[1].controller == "passive");
    REQUIRE(r.marks[5].controller == "smc-ndob");
    REQUIRE(r.marks.back().reason == "done");

    const double rate = cfg.loop.rate_hz;
    for (int n : {1, 2}) {
        const std::uint64_t w0 = mark_tick(r, MarkKind::WindowStart, n), w1 = mark_tick(r, MarkKind::WindowEnd, n);
        REQUIRE(w1 - w0 == static_cast<std::uint64_t>(std::llround(spec.duration_s * rate)));
        // In the window the command is the profile itself: 0.01 sin(pi t), t from the window's start.
        double worst = 0.0, follow = 0.0;
        for (const daemon::TickRecord& t : r.ticks) {
            if (t.tick < w0 || t.tick >= w1) continue;
            REQUIRE(t.state == LoopState::Armed);
            const double tp = static_cast<double>(t.tick - w0) / rate;
            worst = std::max(worst, std::fabs(t.road_cmd - 0.01 * std::sin(M_PI * tp)));
            follow = std::max(follow, std::fabs(t.x_road - t.road_cmd));
        }
        INFO("segment " << n << ": command vs profile " << worst << " m, measured vs command " << follow << " m");
        REQUIRE(worst < 1e-6);
        REQUIRE(follow < cfg.channels.road_servo.max_following_error);
        REQUIRE(follow > 0.0);  // the servo model lags: the measured road is not the command
    }
    require_road_limits(r, cfg.channels.road_servo, rate);
    require_safe_unless_armed(r, cfg.channels.valve.safe_v);
    REQUIRE(r.ticks.front().road_cmd == 0.0);
    REQUIRE(r.ticks.back().road_cmd == 0.0);
    REQUIRE(r.ticks.back().state == LoopState::Idle);
    REQUIRE(r.result.lost_records == 0);
}

TEST_CASE("experiment: stopped in the middle of a window, the road ramps home within its limits and the valve goes safe") {
    const config::DaemonConfig cfg = test::sim_config();
    const config::ExperimentSpec spec = config::load_experiment(test::source("tests/experiment/data/short-sine.yaml"));
    // Zeroing (500 samples), settle 1 s, ramp 1 s: the first window starts near tick 2500;
    // stop 1.5 s into it, where the sine is at its trough and moving.
    TempFile rec("stop.rec");
    const test::Run r = test::run(cfg, spec, rec.path, 4000);
    REQUIRE(std::string(r.result.end.end_reason) == "stopped");
    REQUIRE(r.marks.back().kind == MarkKind::ExperimentEnd);
    REQUIRE(r.marks.back().reason == "stopped");
    REQUIRE(r.marks.back().n == 1);
    // The window was cut: its end is marked at the stop.
    REQUIRE(mark_tick(r, MarkKind::WindowEnd, 1) == 4000);
    const std::uint64_t stop = mark_tick(r, MarkKind::ExperimentEnd, 0);
    REQUIRE(stop == 4000);
    require_road_limits(r, cfg.channels.road_servo, cfg.loop.rate_hz);
    require_safe_unless_armed(r, cfg.channels.valve.safe_v);
    const daemon::TickRecord* at_stop = nullptr;
    for (const daemon::TickRecord& t : r.ticks)
        if (t.tick == stop) at_stop = &t;
    REQUIRE(at_stop != nullptr);
    REQUIRE(at_stop->state == LoopState::Idle);   // disarmed at the stop's own tick
    REQUIRE(std::fabs(at_stop->road_cmd) > 1e-3);  // the plate was away from rest ...
    REQUIRE(r.ticks.back().road_cmd == 0.0);     // ... and is home at the end
    // Home in no more than the shaper's worst case.
    daemon::RoadShaper shaper(cfg.channels.road_servo, cfg.loop.rate_hz);
    REQUIRE(r.ticks.back().tick - stop <= static_cast<std::uint64_t>(shaper.home_ticks()) + 2);
}

TEST_CASE("experiment: a road that does not follow its command is a FAULT; the road ramps home, the valve is safe") {
    // At 5 s of bench time, inside the first window, the drive stalls (servo-stall.yaml) or
    // the road encoder freezes (road-encoder-stuck.yaml): either way the plate's reading
    // leaves its command.
    const std::string scenario = GENERATE(std::string("servo-stall.yaml"), std::string("road-encoder-stuck.yaml"));
    INFO(scenario);
    const config::DaemonConfig cfg = test::sim_config({"sim.scenario=" + test::source("tests/experiment/data/" + scenario)});
    const config::ExperimentSpec spec = config::load_experiment(test::source("tests/experiment/data/short-sine.yaml"));
    TempFile rec("fault.rec");
    const test::Run r = test::run(cfg, spec, rec.path);
    REQUIRE(std::string(r.result.end.end_reason) == "fault");
    REQUIRE(r.result.end.end_fault == daemon::FaultCause::RoadFollowing);
    REQUIRE(r.marks.back().reason == "fault");
    REQUIRE(r.marks.back().fault == "road_following");
    REQUIRE(r.marks.back().n == 1);
    // Latched within the check's time (0.1 s) of the error passing its limit, not before 5 s.
    std::uint64_t fault_tick = 0;
    for (const daemon::TickRecord& t : r.ticks)
        if (t.state == LoopState::Fault) {
            fault_tick = t.tick;
            break;
        }
    REQUIRE(static_cast<double>(fault_tick) * 1e-3 > 5.0);
    REQUIRE(static_cast<double>(fault_tick) * 1e-3 < 6.0);
    require_road_limits(r, cfg.channels.road_servo, cfg.loop.rate_hz);
    require_safe_unless_armed(r, cfg.channels.valve.safe_v);
    REQUIRE(r.ticks.back().road_cmd == 0.0);
    REQUIRE(r.ticks.back().state == LoopState::Fault);  // latched for the operator
}

TEST_CASE("experiment: a road the servo cannot play is refused before anything moves") {
    const config::DaemonConfig cfg = test::sim_config();
    config::ExperimentSpec spec = config::load_experiment(test::source("tests/experiment/data/short-sine.yaml"));
    spec.road.sine.amplitude = 0.05;  // beyond the 0.04 m stroke
    TempFile rec("refused.rec");
    REQUIRE_THROWS_WITH(test::run(cfg, spec, rec.path), Catch::Contains("stroke"));
    spec.road.sine.amplitude = 0.01;
    spec.road.sine.freq = 5.0;  // 0.31 m/s
    REQUIRE_THROWS_WITH(test::run(cfg, spec, rec.path), Catch::Contains("max_velocity"));
    const config::DaemonConfig no_servo = test::sim_config({"channels.road_servo.enabled=false"});
    spec.road.sine.freq = 0.5;
    REQUIRE_THROWS_WITH(test::run(no_servo, spec, rec.path), Catch::Contains("road servo"));
}

TEST_CASE("experiment: a full-speed ramp home from near the stroke's end does not trip the following-error check") {
    // A healthy but slower drive (8 Hz): at 0.2 m/s it lags by 2 zeta / wn = 5.6 mm, more than
    // max_following_error alone; the allowance for the command's speed (road_servo.lag_s) covers it.
    const config::DaemonConfig cfg = test::sim_config({"sim.servo.bandwidth_hz=8"});
    config::ExperimentSpec spec = config::load_experiment(test::source("tests/experiment/data/short-sine.yaml"));
    spec.road.sine.amplitude = 0.035;
    TempFile rec("home.rec");
    // The first window starts near tick 2500; its sine peaks 0.5 s in: stop there.
    const test::Run r = test::run(cfg, spec, rec.path, 3000);
    REQUIRE(std::string(r.result.end.end_reason) == "stopped");
    double peak_v = 0.0;
    for (std::size_t k = 1; k < r.ticks.size(); ++k) {
        REQUIRE(r.ticks[k].state != LoopState::Fault);
        peak_v = std::max(peak_v, std::fabs(r.ticks[k].road_cmd - r.ticks[k - 1].road_cmd) * cfg.loop.rate_hz);
    }
    REQUIRE(peak_v > 0.99 * cfg.channels.road_servo.max_velocity);  // it did home at full speed
    REQUIRE(r.ticks.back().road_cmd == 0.0);
}

TEST_CASE("experiment: repetitions with no settle and no ramp, and a disarm between two segments") {
    const config::DaemonConfig cfg = test::sim_config();
    config::ExperimentSpec spec = config::load_experiment("paper-exp-bump");
    spec.settle_s = 0.0;
    spec.ramp_s = 0.0;  // the bump without roughness starts and (at 1 s) ends flat: nothing to blend
    spec.road.bump.rough = false;
    spec.duration_s = 1.0;
    spec.repetitions = 2;
    spec.controllers = {control::ControllerKind::Passive, control::ControllerKind::SmcNdob};
    TempFile rec("reps.rec");
    const test::Run r = test::run(cfg, spec, rec.path);
    REQUIRE(std::string(r.result.end.end_reason) == "done");
    REQUIRE(r.marks.size() == 1 + 4 * 4 + 1);
    int n = 0;
    for (const daemon::Mark& m : r.marks)
        if (m.kind == MarkKind::SegmentStart) {
            ++n;
            REQUIRE(m.n == n);
            REQUIRE(m.rep == (n <= 2 ? 1 : 2));
            REQUIRE(m.controller == (n % 2 == 1 ? "passive" : "smc-ndob"));
        }
    REQUIRE(n == 4);
    require_road_limits(r, cfg.channels.road_servo, cfg.loop.rate_hz);

    // The sequencer directly: a disarm that lands on the disarmed tick between two segments
    // ends the experiment there, and the next segment is never armed.
    const daemon::ExperimentPlan plan = daemon::make_experiment_plan(spec, cfg.channels, cfg.loop.rate_hz);
    std::unique_ptr<drivers::Daq> daq = daemon::make_daq(cfg, "sim");
    daq->open(cfg.channels);
    daemon::Pipeline pipe(*daq, cfg.channels, daemon::pipeline_spec(cfg));
    std::vector<std::string> marks;
    daemon::ExperimentSequencer seq;
    seq.set_mark_sink([](void* ctx, std::uint64_t, const char* t) { static_cast<std::vector<std::string>*>(ctx)->push_back(t); },
                      &marks);
    std::uint64_t k = 0;
    for (; !pipe.tick().zeroed(); ++k) pipe.tick().run(k, 0, 0);
    pipe.tick().run(k++, 0, 0);
    REQUIRE(seq.start(&plan, pipe, k) == nullptr);
    bool stopped = false;
    for (; seq.active() && k < 100000; ++k) {
        if (!stopped && seq.progress().phase == daemon::ExperimentPhase::Between && seq.progress().segment == 1) {
            seq.request_stop("disarmed");  // what RtLoop does with an operator's disarm
            stopped = true;
        }
        seq.before_tick(pipe, k);
        pipe.tick().run(k, 0, 0);
    }
    REQUIRE(stopped);
    REQUIRE(std::string(seq.progress().end_reason) == "disarmed");
    REQUIRE(seq.progress().end_segment == 1);
    REQUIRE(std::count_if(marks.begin(), marks.end(), [](const std::string& m) { return m.rfind("segment start", 0) == 0; }) == 1);
    REQUIRE(pipe.tick().state() == LoopState::Idle);
}
