// `suspd replay`: identity with the recording's own config, differences with other gains,
// and what a replay refuses or warns about.
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>

#include "../daemon/temp_file.hpp"
#include "recording_rig.hpp"
#include "suspd/offline/replay.hpp"

using namespace suspd;
using daemon::LoopState;

namespace {

// 3 s: zeroing (50 ticks), armed SMC-NDOB, a gain change at 1200, a disarm at 2000,
// SMC selected and armed at 2100.
void scripted(std::uint64_t k, test::RecordingRig& rig) {
    if (k == 1200) rig.gains({{"lambda", "12.5"}, {"eta", "0.1"}});
    if (k == 2000) rig.pipe->tick().disarm();
    if (k == 2100) {
        rig.pipe->select(control::ControllerKind::Smc);
        rig.pipe->tick().arm(nullptr);
    }
}

std::string rewrite_header(const std::string& path, const std::function<void(nlohmann::json&)>& change) {
    daemon::RecordingReader rd;
    REQUIRE(rd.open(path));
    nlohmann::json h = nlohmann::json::parse(rd.header_json());
    change(h);
    const std::string out = path + ".rewritten";
    daemon::RecordingWriter w;
    REQUIRE(w.open(out, h.dump(), daemon::RecordingWriter::OpenMode::Truncate));
    rd.for_each([&](const daemon::TickRecord& t) { w.append(t); }, [&](const daemon::EventRecord& e) { w.append(e); });
    REQUIRE(w.close());
    return out;
}

}  // namespace

TEST_CASE("replay: with the recording's own config every valve output is bit-identical, gain change and re-arm included") {
    test::TempFile f("replay-own");
    test::RecordingRig rig;
    rig.run(f.path, 3000, scripted);
    const daemon::ReplayResult r = daemon::replay_recording(f.path, {});
    CHECK(r.ticks == 3000);
    CHECK(r.identical);
    CHECK(r.differing_ticks == 0);
    CHECK(r.max_abs_du == 0.0);
    CHECK_FALSE(r.first_diff_tick.has_value());
    CHECK(r.supervisor_differences == 0);
    CHECK(r.gain_changes_replayed == 1);
    CHECK(r.recorded.armed_ticks == r.replayed.armed_ticks);
    CHECK(r.recorded.armed_ticks > 2500);
    const nlohmann::ordered_json j = daemon::replay_json(r);
    CHECK(j["identical"] == true);
    CHECK(j["ticks"] == 3000);
    CHECK(j["max_abs_du"] == 0.0);
    CHECK(j["first_diff_tick"].is_null());
}

TEST_CASE("replay: without the recorded gain change the outputs part at exactly its tick") {
    // The same run with the change skipped: --gains with the recording's starting gains.
    test::TempFile f("replay-gainchange");
    test::TempFile g("replay-gains-yaml");
    test::RecordingRig rig;
    rig.run(f.path, 3000, scripted);
    {
        std::ofstream out(g.path);
        out << "lambda: " << rig.cfg.gains.lambda << "\neta: " << rig.cfg.gains.eta << "\n";
    }
    daemon::ReplayOptions o;
    o.gains_file = g.path;
    const daemon::ReplayResult r = daemon::replay_recording(f.path, o);
    CHECK_FALSE(r.identical);
    CHECK(r.gain_changes_skipped == 1);
    REQUIRE(r.first_diff_tick.has_value());
    CHECK(*r.first_diff_tick == 1200);
}

TEST_CASE("replay: other gains differ from the first armed tick and say by how much") {
    test::TempFile f("replay-lambda");
    test::RecordingRig rig;
    rig.run(f.path, 3000, scripted);
    daemon::ReplayOptions o;
    o.sets = {{"gains.lambda", "15"}};
    const daemon::ReplayResult r = daemon::replay_recording(f.path, o);
    CHECK_FALSE(r.identical);
    CHECK_FALSE(r.identity_expected);
    REQUIRE(r.first_diff_tick.has_value());
    // Zeroing ends at tick 49 and arming takes effect on the next tick: the first
    // controlled output is the first that can differ (lambda enters the sliding surface).
    CHECK(*r.first_diff_tick >= 50);
    CHECK(*r.first_diff_tick < 60);
    CHECK(r.max_abs_du > 0.0);
    CHECK(r.rms_du > 0.0);
    CHECK(r.rms_du <= r.max_abs_du);
    CHECK(r.gain_changes_skipped == 1);
    const nlohmann::ordered_json j = daemon::replay_json(r);
    CHECK(j["identical"] == false);
    CHECK(j["first_diff_tick"] == *r.first_diff_tick);
    CHECK(j.contains("rms_du"));
    CHECK(j["metrics"].contains("recorded"));
    CHECK(j["metrics"].contains("replayed"));
}

TEST_CASE("replay: --controller replaces every selection; passive differs from the recorded SMC-NDOB") {
    test::TempFile f("replay-ctrl");
    test::RecordingRig rig;
    rig.run(f.path, 1500);
    daemon::ReplayOptions o;
    o.controller = "passive";
    const daemon::ReplayResult r = daemon::replay_recording(f.path, o);
    CHECK_FALSE(r.identical);
    CHECK(r.replayed.armed_ticks == r.recorded.armed_ticks);
    CHECK(r.replayed.max_u - r.replayed.min_u < 1e-9);  // passive holds the bias voltage
    daemon::ReplayOptions bad;
    bad.controller = "lqr";
    CHECK_THROWS_AS(daemon::replay_recording(f.path, bad), config::ConfigError);
}

TEST_CASE("replay: the supervisor's different decisions are reported at the tick they part") {
    // A tight deflection limit on replay only: the replayed loop faults where the recorded one did not.
    test::TempFile f("replay-sup");
    test::RecordingRig rig;
    rig.run(f.path, 3000);
    daemon::ReplayOptions o;
    o.sets = {{"supervisor.rattle_space", "0.002"}};
    const daemon::ReplayResult r = daemon::replay_recording(f.path, o);
    REQUIRE(r.supervisor_differences > 0);
    REQUIRE_FALSE(r.supervisor_first.empty());
    CHECK(r.supervisor_first[0].recorded_state == LoopState::Armed);
    CHECK(r.supervisor_first[0].replayed_state == LoopState::Fault);
    CHECK(r.replayed.faults >= 1);
    CHECK(r.recorded.faults == 0);
}

TEST_CASE("replay: late ticks (missed slots) replay as they ran, a long gap's FAULT included") {
    test::TempFile f("replay-missed");
    test::RecordingRig rig;
    rig.run(f.path, 2000, {}, [](std::uint64_t k) -> std::uint32_t { return k == 700 ? 2u : k == 1500 ? 80u : 0u; });
    const daemon::ReplayResult r = daemon::replay_recording(f.path, {});
    CHECK(r.identical);
    CHECK(r.recorded.faults == 1);  // the 81-period gap while armed
    CHECK(r.replayed.faults == 1);
}

TEST_CASE("replay: another build, a mid-run start and missing ticks replay with a warning that names why") {
    test::TempFile f("replay-warn");
    test::RecordingRig rig;
    rig.run(f.path, 1200);
    const std::string other = rewrite_header(f.path, [](nlohmann::json& h) { h["build"]["git"] = "v0.0.1-other"; });
    const daemon::ReplayResult a = daemon::replay_recording(other, {});
    CHECK_FALSE(a.identity_expected);
    CHECK(a.identical);  // same code after all
    bool named = false;
    for (const auto& w : a.warnings) named = named || w.find("v0.0.1-other") != std::string::npos;
    CHECK(named);
    std::remove(other.c_str());

    test::TempFile late("replay-late");
    test::RecordingRig rig2;
    rig2.run(late.path, 1200, {}, {}, 300);
    const daemon::ReplayResult b = daemon::replay_recording(late.path, {});
    CHECK_FALSE(b.identity_expected);
    bool says = false;
    for (const auto& w : b.warnings) says = says || w.find("starts at tick 300") != std::string::npos;
    CHECK(says);
}

TEST_CASE("replay: a header without what replay needs, or a file that is no recording, is refused with the reason") {
    test::TempFile f("replay-refuse");
    test::RecordingRig rig;
    rig.run(f.path, 200);
    const std::string nodaq = rewrite_header(f.path, [](nlohmann::json& h) { h.erase("daq"); });
    CHECK_THROWS_WITH(daemon::replay_recording(nodaq, {}), Catch::Contains("daq"));
    std::remove(nodaq.c_str());
    const std::string norate = rewrite_header(f.path, [](nlohmann::json& h) { h["rate_hz"] = "fast"; });
    CHECK_THROWS_WITH(daemon::replay_recording(norate, {}), Catch::Contains("rate_hz"));
    std::remove(norate.c_str());
    const std::string badcfg = rewrite_header(f.path, [](nlohmann::json& h) { h["config"] = "loop:\n  rate: -5\n"; });
    CHECK_THROWS_WITH(daemon::replay_recording(badcfg, {}), Catch::Contains("(the recording's config)"));
    std::remove(badcfg.c_str());
    test::TempFile junk("replay-junk");
    std::ofstream(junk.path) << "not a recording\n";
    CHECK_THROWS(daemon::replay_recording(junk.path, {}));
    CHECK_THROWS(daemon::replay_recording("/nonexistent/suspd.rec", {}));
}

TEST_CASE("replay: --record writes a recording that replays identically in turn") {
    test::TempFile f("replay-src");
    test::TempFile out("replay-out");
    test::RecordingRig rig;
    rig.run(f.path, 2500, scripted);
    daemon::ReplayOptions o;
    o.record = out.path;
    const daemon::ReplayResult r = daemon::replay_recording(f.path, o);
    CHECK(r.identical);
    const daemon::ReplayResult again = daemon::replay_recording(out.path, {});
    CHECK(again.ticks == 2500);
    CHECK(again.identical);
    CHECK(again.gain_changes_replayed == 1);
}

TEST_CASE("replay: the controller in force is the first tick's, whatever the header names (--arm)") {
    test::TempFile f("replay-arm");
    test::RecordingRig rig;
    rig.pipe->select(control::ControllerKind::Smc);  // as --arm smc does, beside loop.controller smc-ndob
    rig.run(f.path, 1500);
    const std::string other = rewrite_header(f.path, [](nlohmann::json& h) { h["controller"] = "passive"; });
    const daemon::ReplayResult r = daemon::replay_recording(other, {});
    CHECK(r.identical);
    std::remove(other.c_str());
}

TEST_CASE("replay: a gain change cut at the event's length applies only its complete pairs, and says so") {
    test::TempFile f("replay-cut");
    test::RecordingRig rig;
    rig.run(f.path, 1500, [](std::uint64_t k, test::RecordingRig& r) {
        if (k != 800) return;
        const control::Gains g = config::apply_gain_overrides(r.pipe->gains(), {{"lambda", "12.5"}});
        r.pipe->set_gains(g);
        // As if the text had been cut at 120 characters inside the second value.
        r.writer.append(daemon::make_event(k, daemon::EventKind::GainChange, "lambda=12.5 eta=1"));
    });
    const daemon::ReplayResult r = daemon::replay_recording(f.path, {});
    CHECK(r.identical);  // eta=1 (cut from something longer) was not applied
    bool warned = false;
    for (const auto& w : r.warnings) warned = warned || w.find("cut") != std::string::npos;
    CHECK(warned);
}

TEST_CASE("replay: --record refuses to overwrite the recording it replays; a header nested too deep is no recording") {
    test::TempFile f("replay-self");
    test::RecordingRig rig;
    rig.run(f.path, 200);
    daemon::ReplayOptions o;
    o.record = f.path;
    CHECK_THROWS_WITH(daemon::replay_recording(f.path, o), Catch::Contains("is the recording being replayed"));
    CHECK(daemon::replay_recording(f.path, {}).ticks == 200);  // untouched

    test::TempFile deep("replay-deep");
    daemon::RecordingWriter w;
    REQUIRE(w.open(deep.path, std::string(100000, '[') + std::string(100000, ']')));
    REQUIRE(w.close());
    daemon::RecordingReader rd;
    CHECK_FALSE(rd.open(deep.path));
    CHECK_THAT(rd.error(), Catch::Contains("nested deeper"));
    CHECK(daemon::json_depth(R"({"a": "[[[[", "b": [[1], {"c": "\"]"}]})") == 3);
}
