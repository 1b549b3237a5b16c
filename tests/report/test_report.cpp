// `suspd report`: armed segments, their metrics from the measured signals (known synthetic
// signals), null where a channel is missing, the JSON keys, damaged and foreign files, the
// figure, and the command's exit status.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "commands.hpp"
#include "suspd/config/daemon_config.hpp"
#include "suspd/control/metrics.hpp"
#include "suspd/offline/report.hpp"
#include "suspd/recording/recording.hpp"

#include "report_fixtures.hpp"
#include "temp_file.hpp"

using namespace suspd::daemon;
using namespace suspd::test::report;
using suspd::control::Metrics;
using suspd::control::Weighting;
using suspd::test::TempFile;

namespace {

// The bench config without the wheel encoder in its channels section.
std::string wheelless_config_text() {
    YAML::Node root = YAML::Load(config_text("bench.yaml"));
    root["channels"].remove("wheel");
    YAML::Emitter em;
    em << root;
    return em.c_str();
}

// IDLE 0..999; ARMED passive (2 m/s^2) 1000..2999; IDLE 3000..3499; ARMED smc-ndob (1 m/s^2)
// 3500..4499; ARMED smc 4500..4999; FAULT (deflection) 5000..5099.
void write_three_segments(const std::string& path, const std::string& hdr) {
    RecordingWriter w(200, 8);
    REQUIRE(w.open(path, hdr));
    for (std::uint64_t i = 0; i < 5100; ++i) {
        if (i < 1000) REQUIRE(w.append(tick(i, LoopState::Idle, 2, 0.0)));
        else if (i < 3000) REQUIRE(w.append(tick(i, LoopState::Armed, 0, 2.0)));
        else if (i < 3500) REQUIRE(w.append(tick(i, LoopState::Idle, 2, 0.0)));
        else if (i < 4500) REQUIRE(w.append(tick(i, LoopState::Armed, 2, 1.0)));
        else if (i < 5000) REQUIRE(w.append(tick(i, LoopState::Armed, 1, 1.0)));
        else REQUIRE(w.append(tick(i, LoopState::Fault, 1, 0.0, 5.0, FaultCause::Deflection)));
    }
    REQUIRE(w.close());
}

}  // namespace

TEST_CASE("report: the decimator keeps every extreme in a bounded number of buckets", "[report]") {
    TraceDecimator d(100);
    double lo = 1e9, hi = -1e9;
    for (int i = 0; i < 123457; ++i) {
        const double v = std::sin(0.001 * i) + 1e-3 * ((i * 7919) % 101);
        lo = std::fmin(lo, v);
        hi = std::fmax(hi, v);
        d.add(i * 1e-3, {v, -v, std::nan(""), 0.0, 1.0, 2.0});
    }
    CHECK(d.samples() == 123457);
    CHECK(d.buckets() <= 200);
    CHECK(d.buckets() >= 100);
    const auto pts = d.points();
    REQUIRE(pts.size() <= 400);
    double plo = 1e9, phi = -1e9, last_t = -1.0;
    for (const auto& p : pts) {
        plo = std::fmin(plo, p.v[0]);
        phi = std::fmax(phi, p.v[0]);
        CHECK(p.t >= last_t);
        last_t = p.t;
        CHECK(std::isnan(p.v[2]));  // a channel the recording has not stays NaN
    }
    CHECK(plo == lo);
    CHECK(phi == hi);
    CHECK(pts.front().t == 0.0);
    CHECK(pts.back().t == Approx(123.456));
}

TEST_CASE("report: armed segments end at disarm, controller change and fault; metrics of known signals",
          "[report]") {
    TempFile f("report-three");
    write_three_segments(f.path, header("comedi", config_text("bench.yaml")));
    const RecordingReport r = analyse_recording(f.path);
    REQUIRE(r.recording);
    CHECK(r.warnings.empty());
    CHECK_FALSE(r.damaged);
    CHECK(r.ticks == 5100);
    CHECK(r.rate_hz == kRate);
    CHECK(r.weighting == Weighting::Iso2631Wk);  // bench.yaml's metrics.weighting
    CHECK(r.weighting_source == "config");
    CHECK(r.tyre.kt == 190000.0);
    CHECK(r.tyre.ms == 30.0);
    CHECK(r.tyre.mu == 5.5);
    REQUIRE(r.segments.size() == 3);

    const Segment& p = r.segments[0];
    CHECK(p.controller == "passive");
    CHECK(p.first_tick == 1000);
    CHECK(p.last_tick == 2999);
    CHECK(p.ticks == 2000);
    CHECK(p.t0 == Approx(1.0).margin(1e-12));
    CHECK(p.t1 == Approx(2.999).margin(1e-12));
    CHECK(p.ended_by == "disarm");
    CHECK(p.fault.empty());
    // 2 s of a 5 Hz sine of amplitude 2: whole periods, RMS 2/sqrt(2), peak 2 (sampled at
    // its crest: 1 kHz is 200 samples per period).
    REQUIRE(p.rms_acc);
    CHECK(*p.rms_acc == Approx(2.0 / std::sqrt(2.0)).epsilon(1e-12));
    CHECK(*p.peak_acc == Approx(2.0).epsilon(1e-12));
    CHECK(*p.peak_x1 == Approx(0.01).epsilon(1e-12));
    CHECK(*p.peak_rsd == Approx((0.01 + 1e-4) / 0.04).epsilon(1e-12));
    CHECK(*p.peak_rtf == Approx(190000.0 * 1e-4 / ((30.0 + 5.5) * 9.81)).epsilon(1e-12));
    CHECK(*p.liftoff_frac == 0.0);
    // The weighted figures: exactly what the accumulator gives for the same samples.
    const Metrics e = expected(1000, 3000, 0, 2.0, Weighting::Iso2631Wk);
    CHECK(*p.rms_acc_w == e.rms_acc_w);
    CHECK(*p.crest_factor == e.crest_factor);
    CHECK(*p.mtvv == e.mtvv);
    CHECK(*p.vdv == e.vdv);
    CHECK(*p.rms_acc == e.rms_acc);
    // Wk at 5 Hz passes about 1.0 (Annex A): the weighted RMS is near the unweighted.
    CHECK(*p.rms_acc_w == Approx(*p.rms_acc).epsilon(0.1));

    const Segment& n = r.segments[1];
    CHECK(n.controller == "smc-ndob");
    CHECK(n.first_tick == 3500);
    CHECK(n.last_tick == 4499);
    CHECK(n.ended_by == "controller change");
    CHECK(*n.rms_acc == Approx(1.0 / std::sqrt(2.0)).epsilon(1e-12));
    CHECK(*n.peak_acc == Approx(1.0).epsilon(1e-12));
    const Metrics en = expected(3500, 4500, 2, 1.0, Weighting::Iso2631Wk);
    CHECK(*n.vdv == en.vdv);
    CHECK(*n.mtvv == en.mtvv);

    const Segment& s = r.segments[2];
    CHECK(s.controller == "smc");
    CHECK(s.first_tick == 4500);
    CHECK(s.last_tick == 4999);
    CHECK(s.ended_by == "fault");
    CHECK(s.fault == "deflection");

    SECTION("the table: a column per segment, the change against the passive one") {
        const std::string t = report_text({r});
        CHECK(t.find("1.1 passive") != std::string::npos);
        CHECK(t.find("1.2 smc-ndob") != std::string::npos);
        CHECK(t.find("1.3 smc") != std::string::npos);
        CHECK(t.find("0.7071 (-50.0%)") != std::string::npos);  // rms_acc: 1/sqrt2 against 2/sqrt2
        CHECK(t.find("fault: deflection") != std::string::npos);
        CHECK(t.find("rms_acc_w") != std::string::npos);
        CHECK(t.find("vdv") != std::string::npos);
    }
}

TEST_CASE("report: the JSON has exactly the documented keys, in order", "[report]") {
    TempFile f("report-json");
    write_three_segments(f.path, header("comedi", config_text("bench.yaml")));
    const nlohmann::ordered_json j = report_json({analyse_recording(f.path)});
    REQUIRE(j.is_object());
    REQUIRE(j.begin().key() == "recordings");
    REQUIRE(j["recordings"].size() == 1);
    const auto& rec = j["recordings"][0];
    std::vector<std::string> rkeys;
    for (auto it = rec.begin(); it != rec.end(); ++it) rkeys.push_back(it.key());
    REQUIRE(rkeys.size() >= 3);
    CHECK(std::vector<std::string>(rkeys.begin(), rkeys.begin() + 3) ==
          std::vector<std::string>{"path", "weighting", "segments"});
    CHECK(rec["path"] == f.path);
    CHECK(rec["weighting"] == "iso2631-wk");
    REQUIRE(rec["segments"].size() == 3);
    const std::vector<std::string> want = {"controller", "t0",       "t1",      "rms_acc",  "rms_acc_w", "crest_factor",
                                           "mtvv",       "vdv",      "peak_acc", "peak_x1", "peak_rsd",  "peak_rtf"};
    for (const auto& s : rec["segments"]) {
        std::vector<std::string> keys;
        for (auto it = s.begin(); it != s.end(); ++it) keys.push_back(it.key());
        REQUIRE(keys.size() >= want.size());
        CHECK(std::vector<std::string>(keys.begin(), keys.begin() + static_cast<long>(want.size())) == want);
        for (std::size_t k = 3; k < want.size(); ++k) CHECK(s[want[k]].is_number());
    }
    CHECK(rec["segments"][0]["controller"] == "passive");
    CHECK(rec["segments"][0]["t0"].get<double>() == Approx(1.0));
    CHECK(rec["segments"][2]["fault"] == "deflection");
    CHECK(rec["segments"][0]["fault"].is_null());
}

TEST_CASE("report: a config without the wheel encoder gives null rsd and rtf", "[report]") {
    TempFile f("report-wheelless");
    write_three_segments(f.path, header("comedi", wheelless_config_text()));
    const RecordingReport r = analyse_recording(f.path);
    REQUIRE(r.recording);
    CHECK_FALSE(r.channels.wheel);
    CHECK(r.channels.road);
    REQUIRE(r.segments.size() == 3);
    const Segment& p = r.segments[0];
    CHECK_FALSE(p.peak_rsd);
    CHECK_FALSE(p.peak_rtf);
    CHECK_FALSE(p.liftoff_frac);
    REQUIRE(p.peak_x1);
    CHECK(*p.peak_x1 == Approx(0.01).epsilon(1e-12));
    CHECK(*p.rms_acc == Approx(std::sqrt(2.0)).epsilon(1e-12));
    // The acceleration figures do not depend on the wheel.
    CHECK(*p.vdv == expected(1000, 3000, 0, 2.0, Weighting::Iso2631Wk, false).vdv);
    const auto j = report_json({r});
    CHECK(j["recordings"][0]["segments"][0]["peak_rsd"].is_null());
    CHECK(j["recordings"][0]["segments"][0]["peak_rtf"].is_null());
    CHECK(j["recordings"][0]["segments"][0]["peak_x1"].is_number());
    const std::string t = report_text({r});
    CHECK(t.find("not measured: wheel") != std::string::npos);
    const auto line = t.substr(t.find("peak_rsd"), t.find('\n', t.find("peak_rsd")) - t.find("peak_rsd"));
    CHECK(line.find('-') != std::string::npos);
    CHECK(line.find("0.") == std::string::npos);
}

TEST_CASE("report: --weighting chooses the filter, and the JSON says which", "[report]") {
    TempFile f("report-weighting");
    write_three_segments(f.path, header("comedi", config_text("bench.yaml")));
    for (const Weighting w : {Weighting::PaperEq46, Weighting::Iso2631Wd, Weighting::Iso2631Wk}) {
        ReportOptions o;
        o.weighting = suspd::control::to_string(w);
        const RecordingReport r = analyse_recording(f.path, o);
        REQUIRE(r.segments.size() == 3);
        CHECK(r.weighting == w);
        CHECK(r.weighting_source == "--weighting");
        const Metrics e = expected(1000, 3000, 0, 2.0, w);
        CHECK(*r.segments[0].rms_acc_w == e.rms_acc_w);
        CHECK(*r.segments[0].vdv == e.vdv);
        CHECK(report_json({r})["recordings"][0]["weighting"] == suspd::control::to_string(w));
    }
    // The config's metrics.weighting, when the recording's config has it.
    YAML::Node root = YAML::Load(config_text("bench.yaml"));
    root["metrics"]["weighting"] = "paper-eq46";
    YAML::Emitter em;
    em << root;
    TempFile g("report-weighting-cfg");
    write_three_segments(g.path, header("comedi", em.c_str()));
    const RecordingReport r = analyse_recording(g.path);
    CHECK(r.weighting == Weighting::PaperEq46);
    CHECK(r.weighting_source == "config");
    // None in the config: ISO 2631 Wk.
    root.remove("metrics");
    YAML::Emitter em2;
    em2 << root;
    TempFile h("report-weighting-none");
    write_three_segments(h.path, header("comedi", em2.c_str()));
    const RecordingReport d = analyse_recording(h.path);
    CHECK(d.weighting == Weighting::Iso2631Wk);
    CHECK(d.weighting_source == "default");
    CHECK(d.warnings.empty());
}

TEST_CASE("report: a sim-backend recording takes the tyre from its scenario's plant", "[report]") {
    TempFile f("report-sim");
    write_three_segments(f.path, header("sim", config_text("sim.yaml")));
    const RecordingReport r = analyse_recording(f.path);
    REQUIRE(r.recording);
    CHECK(r.tyre.source.find("paper-bump") != std::string::npos);
    CHECK(r.tyre.kt > 0.0);
    CHECK(r.segments.size() == 3);
}

TEST_CASE("report: a tick gap ends a segment and marks the recording damaged", "[report]") {
    TempFile f("report-gap");
    RecordingWriter w(64, 8);
    REQUIRE(w.open(f.path, header("comedi", config_text("bench.yaml"))));
    for (std::uint64_t i = 0; i < 400; ++i)
        if (i != 200) REQUIRE(w.append(tick(i, LoopState::Armed, 2, 1.0)));
    REQUIRE(w.close());
    const RecordingReport r = analyse_recording(f.path);
    REQUIRE(r.segments.size() == 2);
    CHECK(r.segments[0].ended_by == "tick gap");
    CHECK(r.segments[0].last_tick == 199);
    CHECK(r.segments[1].first_tick == 201);
    CHECK(r.segments[1].ended_by == "end");
    CHECK(r.damaged);
    CHECK_FALSE(r.warnings.empty());
}

TEST_CASE("report: no armed segment, foreign files, torn and hostile recordings", "[report]") {
    SECTION("no armed segment: an empty list") {
        TempFile f("report-idle");
        RecordingWriter w;
        REQUIRE(w.open(f.path, header("comedi", config_text("bench.yaml"))));
        for (std::uint64_t i = 0; i < 100; ++i) REQUIRE(w.append(tick(i, LoopState::Idle, 2, 1.0)));
        REQUIRE(w.close());
        const RecordingReport r = analyse_recording(f.path);
        CHECK(r.recording);
        CHECK(r.segments.empty());
        CHECK(report_json({r})["recordings"][0]["segments"].empty());
        CHECK(report_text({r}).find("no armed segment") != std::string::npos);
    }
    SECTION("not a recording") {
        TempFile f("report-foreign");
        put(f.path, "this is not a recording\n");
        const RecordingReport r = analyse_recording(f.path);
        CHECK_FALSE(r.recording);
        CHECK_FALSE(r.error.empty());
        const RecordingReport m = analyse_recording(f.path + "-missing");
        CHECK_FALSE(m.recording);
        const auto j = report_json({r, m});
        CHECK(j["recordings"][0]["segments"].empty());
        CHECK(j["recordings"][0]["weighting"].is_null());
        CHECK(report_text({r}).find("not a recording") != std::string::npos);
    }
    SECTION("torn: reported as far as it reads") {
        TempFile f("report-torn");
        write_three_segments(f.path, header("comedi", config_text("bench.yaml")));
        auto bytes = suspd::test::read_bytes(f.path);
        bytes.resize(bytes.size() - 100);
        put(f.path, std::string(bytes.begin(), bytes.end()));
        const RecordingReport r = analyse_recording(f.path);
        CHECK(r.recording);
        CHECK(r.damaged);
        CHECK(r.segments.size() == 3);  // the last block (the fault ticks and more) is gone
    }
    SECTION("hostile headers and values") {
        for (const std::string& h : {std::string("[1,2]"), std::string("{\"rate_hz\":-5,\"config\":\"{{{: [\"}"),
                                    std::string("{\"rate_hz\":1e300,\"config\":\"channels: 3\"}"),
                                    std::string("{\"rate_hz\":1000,\"config\":\"loop: {rate: nope}\"}"),
                                    std::string("not json")}) {
            TempFile f("report-hostile");
            RecordingWriter w;
            REQUIRE(w.open(f.path, h));
            for (std::uint64_t i = 0; i < 300; ++i) {
                TickRecord t = tick(i, i % 50 < 40 ? LoopState::Armed : LoopState::Idle, static_cast<std::uint8_t>(i / 100 * 90), 1.0);
                if (i % 7 == 0) t.acc = std::nan("");
                if (i % 11 == 0) t.x_wheel = 1e300;
                if (i == 150) t.t_ns = INT64_MIN;
                t.state = i == 260 ? static_cast<LoopState>(7) : t.state;
                REQUIRE(w.append(t));
            }
            REQUIRE(w.close());
            ReportOptions o;
            o.traces = true;
            const RecordingReport r = analyse_recording(f.path, o);
            CHECK(r.recording);
            CHECK_FALSE(r.warnings.empty());
            CHECK_FALSE(r.segments.empty());
            (void)report_json({r}).dump();
            (void)report_text({r});
        }
    }
}

TEST_CASE("report: the figure is a PNG, or a clear refusal without python/matplotlib", "[report]") {
    TempFile f("report-fig");
    write_three_segments(f.path, header("comedi", wheelless_config_text()));
    ReportOptions o;
    o.traces = true;
    o.trace_buckets = 300;
    const RecordingReport r = analyse_recording(f.path, o);
    REQUIRE(r.segments.size() == 3);
    CHECK(r.segments[0].trace.size() <= 2 * 2 * 300);  // at most 2 x 300 buckets, 2 points each
    CHECK_FALSE(r.segments[0].trace.empty());
    CHECK(r.segments[0].trace.front().t == 0.0);  // from the segment's start
    CHECK_FALSE(figure_script_path().empty());

    TempFile png("report-fig-png");
    const FigureResult none = write_figure({r}, png.path, "/nonexistent/python3");
    CHECK_FALSE(none.ok);
    CHECK(none.message.find("python3") != std::string::npos);

    if (!python_has_matplotlib()) {
        WARN("no python3 with matplotlib: the PNG itself is not checked");
        return;
    }
    const FigureResult fig = write_figure({r, r}, png.path, kPython);
    INFO(fig.message);
    REQUIRE(fig.ok);
    const auto bytes = suspd::test::read_bytes(png.path);
    REQUIRE(bytes.size() > 8);
    const unsigned char magic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    CHECK(std::equal(magic, magic + 8, bytes.begin()));
}

TEST_CASE("report command: exit status 0, 1 (damaged), 2 (no recording, or the figure failed)", "[report]") {
    TempFile good("report-cmd-good"), torn("report-cmd-torn"), foreign("report-cmd-foreign");
    write_three_segments(good.path, header("comedi", config_text("bench.yaml")));
    write_three_segments(torn.path, header("comedi", config_text("bench.yaml")));
    auto b = suspd::test::read_bytes(torn.path);
    b.resize(b.size() - 10);
    put(torn.path, std::string(b.begin(), b.end()));
    put(foreign.path, "SUSPDRE");
    std::string out;

    ReportArgs a;
    a.files = {good.path};
    a.json = true;
    CHECK(run_report(a, out) == kExitOk);
    const auto j = nlohmann::json::parse(out);
    CHECK(j["recordings"][0]["segments"].size() == 3);

    a.files = {good.path, foreign.path};
    CHECK(run_report(a, out) == kExitOk);
    CHECK(nlohmann::json::parse(out)["recordings"].size() == 2);

    a.files = {good.path, torn.path};
    CHECK(run_report(a, out) == kExitRecordingDamaged);

    a.files = {foreign.path};
    CHECK(run_report(a, out) == kExitBadInput);

    a.json = false;
    a.files = {good.path, good.path};
    CHECK(run_report(a, out) == kExitOk);
    CHECK(out.find("2.3 smc") != std::string::npos);

    // --png without python: the table still prints, exit 2.
    TempFile png("report-cmd-png");
    ::setenv("SUSPD_PYTHON", "/nonexistent/python3", 1);
    a.png = png.path;
    CHECK(run_report(a, out) == kExitBadInput);
    ::unsetenv("SUSPD_PYTHON");
    CHECK(out.find("1.1 passive") != std::string::npos);
}
