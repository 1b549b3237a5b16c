// `suspd sim --record` and `--road-from`: a simulated run as a recording replays
// bit-identically, and its measured road drives the simulated bench to the same metrics.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "../daemon/temp_file.hpp"
#include "suspd/offline/replay.hpp"
#include "suspd/offline/sim_run.hpp"

using namespace suspd;

namespace {

struct Recorded {
    config::Scenario sc;
    daemon::SimRunResult run;
};

Recorded record(const std::string& path, const std::string& scenario, std::vector<config::Override> sets) {
    sets.push_back({"control.controllers", "smc-ndob"});
    config::ScenarioOptions opt;
    opt.sets = sets;
    Recorded r{config::load_scenario(scenario, opt), {}};
    daemon::RecordingWriter w;
    REQUIRE(w.open(path, daemon::sim_recording_header(r.sc, control::ControllerKind::SmcNdob, sets),
                   daemon::RecordingWriter::OpenMode::Truncate));
    daemon::SimRunExtras x;
    x.record = &w;
    r.run = daemon::run_scenario(r.sc, control::ControllerKind::SmcNdob, nullptr, x);
    REQUIRE(w.close());
    return r;
}

}  // namespace

TEST_CASE("sim --record: a simulated run replays bit-identically, bench sensor noise and a gain override included") {
    test::TempFile f("sim-record");
    const Recorded r = record(f.path, "paper-sin", {{"sensors.level", "bench"}, {"gains.lambda", "12.25"}});
    const daemon::ReplayResult rep = daemon::replay_recording(f.path, {});
    CHECK(rep.ticks == static_cast<std::uint64_t>(r.run.ticks));
    CHECK(rep.identical);
    daemon::ReplayOptions other;
    other.sets = {{"gains.lambda", "10"}};
    CHECK_FALSE(daemon::replay_recording(f.path, other).identical);
}

TEST_CASE("sim --road-from: the road replay of a sim recording reproduces its metrics to a fraction of a percent") {
    // Not exactly: the road is the road encoder's reading at the control rate (1 kHz),
    // interpolated linearly between ticks for the plant's 10 kHz substeps, where the run
    // itself evaluated the road's formula at every substep.
    for (const char* scenario : {"paper-bump", "iso-b"}) {
        INFO(scenario);
        test::TempFile f("road-from");
        const Recorded r = record(f.path, scenario, {});
        double duration = 0.0;
        daemon::SimRunExtras x;
        x.road = daemon::road_from_recording(f.path, &duration);
        CHECK(duration == Approx(r.sc.duration).margin(2.0 / r.sc.control_rate_hz));
        config::Scenario sc = r.sc;
        sc.duration = duration;
        const daemon::SimRunResult again = daemon::run_scenario(sc, control::ControllerKind::SmcNdob, nullptr, x);
        const control::Metrics& a = r.run.metrics;
        const control::Metrics& b = again.metrics;
        CHECK(b.rms_acc_w == Approx(a.rms_acc_w).epsilon(0.005));
        CHECK(b.rms_acc == Approx(a.rms_acc).epsilon(0.005));
        CHECK(b.peak_acc == Approx(a.peak_acc).epsilon(0.01));
        CHECK(b.peak_x1 == Approx(a.peak_x1).epsilon(0.005));
        CHECK(b.peak_rsd == Approx(a.peak_rsd).epsilon(0.005));
        CHECK(b.peak_rtf == Approx(a.peak_rtf).epsilon(0.005));
    }
}

TEST_CASE("sim --road-from: a recording without a moving road, or no recording, is refused with the reason") {
    test::TempFile f("road-flat");
    {
        daemon::RecordingWriter w;
        REQUIRE(w.open(f.path, "{}"));
        for (std::uint64_t k = 0; k < 100; ++k) {
            daemon::TickRecord t;
            t.tick = k;
            t.t_ns = static_cast<std::int64_t>(k) * 1'000'000;
            REQUIRE(w.append(t));
        }
        REQUIRE(w.close());
    }
    CHECK_THROWS_WITH(daemon::road_from_recording(f.path, nullptr), Catch::Contains("never moves"));
    CHECK_THROWS(daemon::road_from_recording("/nonexistent.rec", nullptr));
}

TEST_CASE("sim --record: --gains on replay replaces the recorded gains (and then the outputs differ)") {
    test::TempFile f("sim-gains");
    test::TempFile g("sim-gains-yaml");
    record(f.path, "paper-sin", {{"gains.lambda", "12.25"}});
    {
        std::ofstream out(g.path);
        out << "lambda: 12.25\n";
    }
    daemon::ReplayOptions same;
    same.gains_file = g.path;
    // The scenario's other gains are those of the file's defaults, lambda as recorded.
    const daemon::ReplayResult a = daemon::replay_recording(f.path, same);
    std::ofstream(g.path) << "lambda: 20\n";
    const daemon::ReplayResult b = daemon::replay_recording(f.path, same);
    CHECK_FALSE(b.identical);
    CHECK(b.first_diff_tick.has_value());
    (void)a;
}

TEST_CASE("sim --record --plant: the plant file's values are in the header, so replay needs no file") {
    test::TempFile rec("sim-plant");
    test::TempFile pf("sim-plant-yaml");
    std::ofstream(pf.path) << "ms0: 37.5\ncs: 212.25\ntau_v: 0.015\n";
    config::ScenarioOptions opt;
    opt.plant_file = pf.path;
    opt.sets = {{"control.controllers", "smc-ndob"}, {"duration", "3"}};
    const config::Scenario sc = config::load_scenario("paper-bump", opt);
    REQUIRE(sc.plant.cs == 212.25);
    {
        daemon::RecordingWriter w;
        REQUIRE(w.open(rec.path, daemon::sim_recording_header(sc, control::ControllerKind::SmcNdob, opt.sets),
                       daemon::RecordingWriter::OpenMode::Truncate));
        daemon::SimRunExtras x;
        x.record = &w;
        (void)daemon::run_scenario(sc, control::ControllerKind::SmcNdob, nullptr, x);
        REQUIRE(w.close());
    }
    std::filesystem::remove(pf.path);  // gone: the header alone must rebuild the plant
    const daemon::ReplayResult rep = daemon::replay_recording(rec.path, {});
    CHECK(rep.identical);
    CHECK(rep.ticks == 3000);
}
