// `suspd report` of an experiment's recording: its windows are the segments (metrics over
// the window's ticks only), the summary per controller (means over repetitions, the change
// against passive), a fault's end, events written late, the live builder, the paper's
// tables in the text, and the files next to the recording.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.hpp"
#include "suspd/offline/report.hpp"
#include "suspd/offline/report_builder.hpp"
#include "suspd/offline/report_files.hpp"
#include "suspd/offline/report_paper.hpp"
#include "suspd/realtime/experiment_marks.hpp"
#include "suspd/recording/recording.hpp"

#include "report_fixtures.hpp"
#include "temp_file.hpp"

using namespace suspd::daemon;
using namespace suspd::test::report;
using suspd::control::Weighting;
using suspd::test::TempFile;

namespace {

namespace fs = std::filesystem;

struct Plan {
    std::vector<TickRecord> ticks;
    std::vector<EventRecord> events;  // in tick order
};

EventRecord mark_event(std::uint64_t tick, const MarkView& m) {
    char buf[EventRecord::kTextSize];
    format_mark(buf, sizeof buf, m);
    return make_event(tick, EventKind::Experiment, buf);
}

struct SegmentSpec {
    const char* controller;
    std::uint8_t id;  // ControllerKind: 0 passive, 1 smc, 2 smc-ndob
    double a;         // m/s^2, the amplitude of its acceleration
    int rep;
};

// Segment n (from 1) starts at S = 100 + 1000 (n - 1) and is ARMED under its controller for
// 900 ticks; its window is [S + 200, S + 800): 600 ticks, three whole periods of the 5 Hz
// sine. IDLE between segments. A spike of 50 m/s^2 (and 0.5 m) at S + 199 and at S + 800,
// the ticks just outside the window. `experiment start` at tick 50, `experiment end
// reason=done` at the last segment's S + 950.
constexpr std::uint64_t seg_start(int n) { return 100 + 1000 * static_cast<std::uint64_t>(n - 1); }

Plan experiment(const char* name, const char* road, const std::vector<SegmentSpec>& segs, int reps) {
    Plan p;
    const int of = static_cast<int>(segs.size());
    const std::uint64_t end = seg_start(of) + 950;
    MarkView m;
    m.kind = MarkKind::ExperimentStart;
    m.name = name;
    m.of = of;
    m.rep = reps;
    p.events.push_back(mark_event(50, m));
    for (std::uint64_t i = 0; i < end + 50; ++i) {
        const int n = i < 100 ? 0 : static_cast<int>((i - 100) / 1000) + 1;
        const bool in = n >= 1 && n <= of && i < seg_start(n) + 900;
        TickRecord t = in ? tick(i, LoopState::Armed, segs[n - 1].id, segs[n - 1].a) : tick(i, LoopState::Idle, 0, 0.0);
        if (in && (i == seg_start(n) + 199 || i == seg_start(n) + 800)) {
            t.acc = 50.0;
            t.x_chassis = 0.5;
        }
        p.ticks.push_back(t);
    }
    for (int n = 1; n <= of; ++n) {
        const std::uint64_t s = seg_start(n);
        MarkView g;
        g.kind = MarkKind::SegmentStart;
        g.n = n;
        g.of = of;
        g.rep = segs[n - 1].rep;
        g.controller = segs[n - 1].controller;
        g.road = road;
        p.events.push_back(mark_event(s, g));
        MarkView w;
        w.n = n;
        w.kind = MarkKind::WindowStart;
        p.events.push_back(mark_event(s + 200, w));
        w.kind = MarkKind::WindowEnd;
        p.events.push_back(mark_event(s + 800, w));
        w.kind = MarkKind::SegmentEnd;
        p.events.push_back(mark_event(s + 900, w));
    }
    MarkView e;
    e.kind = MarkKind::ExperimentEnd;
    e.reason = "done";
    p.events.push_back(mark_event(end, e));
    return p;
}

const std::vector<SegmentSpec> kThree = {{"passive", 0, 2.0, 1}, {"smc", 1, 1.5, 1}, {"smc-ndob", 2, 1.0, 1}};

// The plan stopped at tick f: the events from f on are dropped, the experiment ends at
// f + 50 with `reason` (and `fault`, n); with a fault the loop is in FAULT from f on.
void stop_at(Plan& p, std::uint64_t f, int n, const char* reason, const char* fault) {
    std::erase_if(p.events, [f](const EventRecord& e) { return e.tick >= f; });
    MarkView e;
    e.kind = MarkKind::ExperimentEnd;
    e.reason = reason;
    e.fault = fault != nullptr ? fault : "";
    e.n = n;
    p.events.push_back(mark_event(f + 50, e));
    if (fault != nullptr)
        for (TickRecord& t : p.ticks)
            if (t.tick >= f) {
                t.state = LoopState::Fault;
                t.fault = FaultCause::RoadFollowing;
            }
}

std::string bench_header() { return header("comedi", config_text("bench.yaml")); }

// Each event before the ticks at or after it (each block flushed as soon as it has one).
void write_early(const std::string& path, const std::string& hdr, const Plan& p) {
    RecordingWriter w(64, 8);
    REQUIRE(w.open(path, hdr, RecordingWriter::OpenMode::Truncate));
    std::size_t e = 0;
    for (const TickRecord& t : p.ticks) {
        bool any = false;
        for (; e < p.events.size() && p.events[e].tick <= t.tick; ++e, any = true) REQUIRE(w.append(p.events[e]));
        if (any) REQUIRE(w.flush());
        REQUIRE(w.append(t));
    }
    for (; e < p.events.size(); ++e) REQUIRE(w.append(p.events[e]));
    REQUIRE(w.close());
}

// Every event after every tick, as a blocked recorder thread could leave them.
void write_late(const std::string& path, const std::string& hdr, const Plan& p) {
    RecordingWriter w(64, 8);
    REQUIRE(w.open(path, hdr, RecordingWriter::OpenMode::Truncate));
    for (const TickRecord& t : p.ticks) REQUIRE(w.append(t));
    REQUIRE(w.flush());
    for (const EventRecord& e : p.events) REQUIRE(w.append(e));
    REQUIRE(w.close());
}

// The report made live: each event added just before its tick.
RecordingReport live(const std::string& path, const std::string& hdr, const Plan& p, const ReportOptions& opt = {}) {
    ReportBuilder b(path, hdr, opt);
    std::size_t e = 0;
    for (const TickRecord& t : p.ticks) {
        for (; e < p.events.size() && p.events[e].tick <= t.tick; ++e) b.add_event(p.events[e]);
        b.add_tick(t);
    }
    for (; e < p.events.size(); ++e) b.add_event(p.events[e]);
    return b.finish();
}

std::string dump(const RecordingReport& r) { return report_json({r}).dump(); }

std::vector<std::string> keys(const nlohmann::ordered_json& j) {
    std::vector<std::string> k;
    for (auto it = j.begin(); it != j.end(); ++it) k.push_back(it.key());
    return k;
}

struct TempDir {
    std::string path;
    explicit TempDir(const std::string& stem) : path(TempFile(stem).path) { fs::create_directories(path); }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
};

bool exists(const std::string& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec);
}

std::string read_text(const std::string& p) {
    const auto b = suspd::test::read_bytes(p);
    return {b.begin(), b.end()};
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Sets ReportArgs::save; false when commands.hpp does not declare it (yet).
template <class Args>
bool set_save(Args& a) {
    if constexpr (requires { a.save; }) {
        a.save = true;
        return true;
    } else {
        return false;
    }
}

}  // namespace

TEST_CASE("report: an experiment's windows are its segments, metrics over the window only", "[report][experiment]") {
    TempFile f("report-exp");
    write_early(f.path, bench_header(), experiment("bench-check", "sine", kThree, 1));
    const RecordingReport r = analyse_recording(f.path);
    REQUIRE(r.recording);
    CHECK(r.warnings.empty());
    REQUIRE(r.segments.size() == 3);  // the armed settle before each window is no segment
    for (int n = 1; n <= 3; ++n) {
        const Segment& g = r.segments[static_cast<std::size_t>(n - 1)];
        const SegmentSpec& spec = kThree[static_cast<std::size_t>(n - 1)];
        INFO("segment " << n);
        CHECK(g.controller == spec.controller);
        CHECK(g.controller_id == spec.id);
        CHECK(g.first_tick == seg_start(n) + 200);  // the window start's tick is in
        CHECK(g.last_tick == seg_start(n) + 799);   // the window end's tick is not
        CHECK(g.ticks == 600);
        CHECK(g.t0 == Approx(static_cast<double>(seg_start(n) + 200) / kRate).margin(1e-12));
        CHECK(g.ended_by == "window end");
        REQUIRE(g.window);
        CHECK(g.window->n == n);
        CHECK(g.window->of == 3);
        CHECK(g.window->rep == 1);
        CHECK(g.window->road == "sine");
        CHECK(g.window->completed);
        // The spikes at S + 199 and S + 800 are outside: peak and RMS are the sine's alone.
        REQUIRE(g.peak_acc);
        CHECK(*g.peak_acc == Approx(spec.a).epsilon(1e-12));
        CHECK(*g.peak_x1 == Approx(0.01).epsilon(1e-12));
        CHECK(*g.rms_acc == Approx(spec.a / std::sqrt(2.0)).epsilon(1e-12));
        const auto e = expected(seg_start(n) + 200, seg_start(n) + 800, spec.id, spec.a, Weighting::Iso2631Wk);
        CHECK(*g.rms_acc_w == e.rms_acc_w);
        CHECK(*g.vdv == e.vdv);
        CHECK(*g.peak_rsd == e.peak_rsd);
        CHECK(*g.peak_rtf == e.peak_rtf);
    }

    REQUIRE(r.experiment);
    const ExperimentSummary& x = *r.experiment;
    CHECK(x.name == "bench-check");
    CHECK(x.road == "sine");
    CHECK(x.segments == 3);
    CHECK(x.repetitions == 1);
    CHECK(x.end.reason == "done");
    CHECK(x.end.fault.empty());
    REQUIRE(x.end.t);
    CHECK(*x.end.t == Approx((seg_start(3) + 950) / kRate).margin(1e-9));
    REQUIRE(x.controllers.size() == 3);
    CHECK(x.controllers[0].controller == "passive");
    CHECK(x.controllers[1].controller == "smc");
    CHECK(x.controllers[2].controller == "smc-ndob");
    for (std::size_t c = 0; c < 3; ++c) {
        const ControllerSummary& s = x.controllers[c];
        CHECK(s.repetitions == 1);
        CHECK(s.cut_short == 0);
        CHECK(*s.rms_acc.mean == *r.segments[c].rms_acc);  // one repetition: the window's own
        CHECK(*s.rms_acc_w.mean == *r.segments[c].rms_acc_w);
        CHECK(*s.peak_rtf.mean == *r.segments[c].peak_rtf);
        CHECK_FALSE(s.rms_acc.min);  // no spread of one
    }
    // (1.5 - 2) / 2 and (1 - 2) / 2 of the acceleration; the same deflection everywhere.
    CHECK(*x.controllers[1].rms_acc.change_vs_passive_pct == Approx(-25.0).epsilon(1e-9));
    CHECK(*x.controllers[2].rms_acc.change_vs_passive_pct == Approx(-50.0).epsilon(1e-9));
    CHECK(*x.controllers[2].peak_acc.change_vs_passive_pct == Approx(-50.0).epsilon(1e-9));
    CHECK(*x.controllers[2].peak_x1.change_vs_passive_pct == Approx(0.0).margin(1e-9));
    CHECK(*x.controllers[0].rms_acc.change_vs_passive_pct == 0.0);
}

TEST_CASE("report: an experiment's means over two repetitions, their spread, the change against passive",
          "[report][experiment]") {
    TempFile f("report-exp-reps");
    const std::vector<SegmentSpec> six = {{"passive", 0, 2.0, 1}, {"smc", 1, 1.5, 1}, {"smc-ndob", 2, 1.0, 1},
                                          {"passive", 0, 2.4, 2}, {"smc", 1, 1.5, 2}, {"smc-ndob", 2, 0.8, 2}};
    write_early(f.path, bench_header(), experiment("bench-reps", "bump", six, 2));
    const RecordingReport r = analyse_recording(f.path);
    REQUIRE(r.segments.size() == 6);
    CHECK(r.segments[3].window->rep == 2);
    REQUIRE(r.experiment);
    const auto& cs = r.experiment->controllers;
    REQUIRE(cs.size() == 3);
    const double s2 = std::sqrt(2.0);
    CHECK(cs[0].repetitions == 2);
    CHECK(*cs[0].rms_acc.mean == Approx(2.2 / s2).epsilon(1e-12));
    CHECK(*cs[0].rms_acc.min == Approx(2.0 / s2).epsilon(1e-12));
    CHECK(*cs[0].rms_acc.max == Approx(2.4 / s2).epsilon(1e-12));
    CHECK(*cs[0].peak_acc.mean == Approx(2.2).epsilon(1e-12));
    CHECK(*cs[0].rms_acc_w.mean == Approx((*r.segments[0].rms_acc_w + *r.segments[3].rms_acc_w) / 2).epsilon(1e-14));
    CHECK(*cs[1].rms_acc.min == *cs[1].rms_acc.max);  // the same both times
    CHECK(*cs[2].rms_acc.mean == Approx(0.9 / s2).epsilon(1e-12));
    CHECK(*cs[2].rms_acc.change_vs_passive_pct == Approx((0.9 - 2.2) / 2.2 * 100.0).epsilon(1e-9));
    CHECK(*cs[1].peak_acc.change_vs_passive_pct == Approx((1.5 - 2.2) / 2.2 * 100.0).epsilon(1e-9));

    const std::string t = experiment_text(r);
    CHECK(contains(t, "spread over repetitions"));
    CHECK(contains(t, "(\u221259.1 %)"));  // smc-ndob's RMS against passive's mean
    CHECK(contains(t, "6 segment(s), 2 repetition(s)"));
    CHECK_FALSE(contains(t, "the paper's Table"));  // not the paper's experiment
    const std::string all = report_text({r});
    CHECK(contains(all, "1.4 passive r2"));
    const auto j = report_json({r})["recordings"][0]["experiment"];
    CHECK(j["controllers"][0]["repetitions"] == 2);
    CHECK(j["controllers"][0]["spread"]["rms_acc"]["max"].get<double>() == Approx(2.4 / s2));
}

TEST_CASE("report: an experiment stopped by a fault keeps what was measured and says where and why",
          "[report][experiment]") {
    TempFile f("report-exp-fault");
    Plan p = experiment("bench-fault", "sine", kThree, 1);
    const std::uint64_t fault_at = seg_start(2) + 500;  // 300 ticks into segment 2's window
    stop_at(p, fault_at, 2, "fault", "road_following");
    write_early(f.path, bench_header(), p);
    const RecordingReport r = analyse_recording(f.path);
    REQUIRE(r.segments.size() == 2);
    CHECK(r.segments[0].window->completed);
    const Segment& cut = r.segments[1];
    CHECK(cut.controller == "smc");
    CHECK_FALSE(cut.window->completed);
    CHECK(cut.first_tick == seg_start(2) + 200);
    CHECK(cut.last_tick == fault_at - 1);  // the FAULT tick is not measured
    CHECK(cut.ended_by == "fault");
    CHECK(cut.fault == "road_following");
    REQUIRE(cut.peak_acc);
    CHECK(*cut.peak_acc == Approx(1.5).epsilon(1e-12));  // what it measured, kept

    REQUIRE(r.experiment);
    const ExperimentSummary& x = *r.experiment;
    CHECK(x.end.reason == "fault");
    CHECK(x.end.fault == "road_following");
    CHECK(x.end.segment == 2);
    CHECK(x.end.controller == "smc");
    CHECK(x.end.rep == 1);
    CHECK(*x.end.t == Approx((fault_at + 50) / kRate).margin(1e-9));
    REQUIRE(x.controllers.size() == 2);  // smc-ndob never started
    CHECK(x.controllers[0].repetitions == 1);
    CHECK(x.controllers[0].rms_acc.mean);
    CHECK(x.controllers[1].repetitions == 0);
    CHECK(x.controllers[1].cut_short == 1);
    CHECK_FALSE(x.controllers[1].rms_acc.mean);  // a cut-short window is not averaged

    const std::string t = experiment_text(r);
    CHECK(contains(t, "ended: FAULT (road_following) in segment 2 of 3 (smc, repetition 1)"));
    CHECK(contains(t, "cut short after 0.30 s"));
    CHECK(contains(t, "kept"));
    const auto j = report_json({r})["recordings"][0];
    CHECK(j["experiment"]["end"]["reason"] == "fault");
    CHECK(j["experiment"]["end"]["fault"] == "road_following");
    CHECK(j["experiment"]["end"]["segment"] == 2);
    CHECK(j["experiment"]["end"]["controller"] == "smc");
    CHECK(j["segments"][1]["window"]["completed"] == false);

    SECTION("stopped while ARMED: the window ends at the experiment's end") {
        Plan q = experiment("bench-stop", "sine", kThree, 1);
        stop_at(q, fault_at, 2, "stopped", nullptr);
        write_early(f.path, bench_header(), q);
        const RecordingReport s = analyse_recording(f.path);
        REQUIRE(s.segments.size() == 2);
        CHECK(s.segments[1].last_tick == fault_at + 49);
        CHECK(s.segments[1].ended_by == "experiment stopped");
        CHECK(s.experiment->end.reason == "stopped");
        CHECK(s.experiment->end.segment == 2);
        CHECK(contains(experiment_text(s), "ended: stopped in segment 2 of 3"));
    }
    SECTION("no experiment end at all: unfinished, the open window cut at the recording's end") {
        Plan q = experiment("bench-torn", "sine", kThree, 1);
        std::erase_if(q.events, [fault_at](const EventRecord& e) { return e.tick >= fault_at; });
        q.ticks.resize(fault_at);
        write_early(f.path, bench_header(), q);
        const RecordingReport s = analyse_recording(f.path);
        REQUIRE(s.segments.size() == 2);
        CHECK(s.segments[1].last_tick == fault_at - 1);
        CHECK(s.segments[1].ended_by == "end");
        CHECK(s.experiment->end.reason == "unfinished");
        CHECK(s.experiment->end.segment == 2);
        CHECK(contains(experiment_text(s), "the recording ends before the experiment's end"));
    }
}

TEST_CASE("report: events written after their ticks give the same report (events read first)",
          "[report][experiment]") {
    TempFile f("report-exp-late");
    Plan p = experiment("bench-late", "sine", kThree, 1);
    stop_at(p, seg_start(3) + 400, 3, "fault", "road_following");
    write_early(f.path, bench_header(), p);
    const std::string early = dump(analyse_recording(f.path));
    write_late(f.path, bench_header(), p);
    {  // the late file really has its events behind every tick
        RecordingReader rd;
        REQUIRE(rd.open(f.path));
        RecordingBlock b;
        std::uint64_t last_ticks = 0, first_events = UINT64_MAX;
        while (rd.next_block(b)) {
            if (b.kind == BlockKind::Ticks) last_ticks = b.offset;
            else first_events = std::min(first_events, b.offset);
        }
        REQUIRE(first_events > last_ticks);
    }
    const RecordingReport late = analyse_recording(f.path);
    CHECK(late.segments.size() == 3);
    CHECK(dump(late) == early);
}

TEST_CASE("report: the live builder fed in tick order gives the report of the file", "[report][experiment]") {
    TempFile f("report-exp-live");
    const std::string hdr = bench_header();
    ReportOptions opt;
    opt.traces = true;
    SECTION("an experiment, armed before it starts") {
        Plan p = experiment("bench-live", "bump", kThree, 1);
        for (std::size_t i = 0; i < 50; ++i) p.ticks[i] = tick(i, LoopState::Armed, 2, 1.0);  // no mark yet
        stop_at(p, seg_start(3) + 300, 3, "fault", "road_following");
        write_late(f.path, hdr, p);
        const RecordingReport file = analyse_recording(f.path, opt);
        const RecordingReport now = live(f.path, hdr, p, opt);
        REQUIRE(file.experiment);
        CHECK(file.segments.size() == 3);
        CHECK(dump(now) == dump(file));
        REQUIRE(now.segments.size() == file.segments.size());
        for (std::size_t k = 0; k < now.segments.size(); ++k) {
            REQUIRE(now.segments[k].trace.size() == file.segments[k].trace.size());
            CHECK(now.segments[k].trace.back().v == file.segments[k].trace.back().v);
        }
    }
    SECTION("a recording without marks: the armed segments") {
        Plan p = experiment("unused", "sine", kThree, 1);
        p.events.clear();
        write_early(f.path, hdr, p);
        const RecordingReport file = analyse_recording(f.path);
        CHECK_FALSE(file.experiment);
        CHECK(file.segments.size() == 3);  // the three armed stretches, 900 ticks each
        CHECK(file.segments[0].ticks == 900);
        CHECK(dump(live(f.path, hdr, p)) == dump(file));
    }
}

TEST_CASE("report: the experiment's table in the layout of Tables 4/5, the paper's beside it", "[report][experiment]") {
    TempFile f("report-exp-text");
    SECTION("paper-exp-sin: Table 4") {
        write_early(f.path, bench_header(), experiment("paper-exp-sin", "sine", kThree, 1));
        const RecordingReport r = analyse_recording(f.path);
        const std::string t = experiment_text(r);
        INFO(t);
        for (const char* row : {"Peak acc (m/s^2)", "RMS acc (m/s^2)", "ISO-weighted RMS acc, Wk (m/s^2)",
                                "Peak x1 (m)", "Peak RSD", "Peak RTF"})
            CHECK(contains(t, row));
        CHECK(contains(t, "ISO 2631-1:1997 Wk"));
        CHECK(contains(t, "(\u221250.0 %)"));  // smc-ndob's RMS and peak against passive
        CHECK(contains(t, "(\u221225.0 %)"));
        CHECK(contains(t, "ended: done"));
        // The paper's Table 4, with its percentages: RMS -43.6 % for SMC-NDOB, as its text says.
        CHECK(contains(t, "the paper's Table 4"));
        CHECK(contains(t, "0.0572"));
        CHECK(contains(t, "0.4628"));
        CHECK(contains(t, "(\u221243.6 %)"));
        CHECK(contains(t, "units unstated"));
        // The rows in the paper's order, and the table before the per-window one.
        CHECK(t.find("Peak acc") < t.find("RMS acc"));
        CHECK(t.find("Peak x1") < t.find("Peak RSD"));
        CHECK(t.find("Peak RSD") < t.find("Peak RTF"));
        const std::string all = report_text({r});
        CHECK(all.find("the paper's Table 4") < all.find("1.1 passive"));
        CHECK(contains(all, "3 experiment window(s)"));
        const auto j = report_json({r})["recordings"][0]["experiment"];
        CHECK(j["paper"]["table"] == "Table 4");
        CHECK(j["paper"]["controllers"][2]["change_vs_passive_pct"]["rms_acc"].get<double>() ==
              Approx(-43.636).epsilon(1e-4));
    }
    SECTION("paper-exp-bump: Table 5") {
        write_early(f.path, bench_header(), experiment("paper-exp-bump", "bump", kThree, 1));
        const std::string t = experiment_text(analyse_recording(f.path));
        CHECK(contains(t, "the paper's Table 5"));
        CHECK(contains(t, "0.0491"));
        CHECK(contains(t, "(\u221241.5 %)"));  // its RMS for SMC-NDOB, as its text says
        CHECK_FALSE(contains(t, "Table 4"));
    }
    SECTION("the JSON's experiment object") {
        write_early(f.path, bench_header(), experiment("bench-json", "sine", kThree, 1));
        const auto rec = report_json({analyse_recording(f.path)})["recordings"][0];
        const auto& x = rec["experiment"];
        REQUIRE(x.is_object());
        const auto k = keys(x);
        REQUIRE(k.size() >= 4);
        CHECK(std::vector<std::string>(k.begin(), k.begin() + 4) ==
              std::vector<std::string>{"name", "road", "end", "controllers"});
        CHECK(keys(x["end"]) == std::vector<std::string>{"reason", "fault", "segment", "t", "controller", "rep"});
        CHECK(x["end"]["reason"] == "done");
        CHECK(x["end"]["fault"].is_null());
        CHECK(x["paper"].is_null());
        const std::vector<std::string> want = {"controller", "repetitions", "peak_acc", "rms_acc", "rms_acc_w",
                                               "peak_x1",    "peak_rsd",    "peak_rtf", "change_vs_passive_pct"};
        REQUIRE(x["controllers"].size() == 3);
        for (const auto& c : x["controllers"]) {
            const auto ck = keys(c);
            REQUIRE(ck.size() >= want.size());
            CHECK(std::vector<std::string>(ck.begin(), ck.begin() + static_cast<long>(want.size())) == want);
            CHECK(keys(c["change_vs_passive_pct"]) ==
                  std::vector<std::string>(want.begin() + 2, want.begin() + 8));
        }
        CHECK(x["controllers"][2]["change_vs_passive_pct"]["rms_acc"].get<double>() == Approx(-50.0));
        CHECK(rec["segments"].size() == 3);
        CHECK(rec["segments"][0]["window"]["n"] == 1);
        CHECK(rec["segments"][0]["first_tick"] == seg_start(1) + 200);
    }
}

TEST_CASE("report: marks out of place are warnings, never a crash", "[report][experiment]") {
    TempFile f("report-exp-odd");
    Plan p = experiment("bench-odd", "sine", kThree, 1);
    // The recording begins after the experiment's start; a stray window end; a text that is no mark.
    std::erase_if(p.events, [](const EventRecord& e) { return e.tick == 50; });
    MarkView w;
    w.kind = MarkKind::WindowEnd;
    w.n = 7;
    p.events.push_back(mark_event(seg_start(3) + 920, w));
    p.events.push_back(make_event(seg_start(3) + 930, EventKind::Experiment, "experiment sideways"));
    std::stable_sort(p.events.begin(), p.events.end(),
                     [](const EventRecord& a, const EventRecord& b) { return a.tick < b.tick; });
    write_early(f.path, bench_header(), p);
    const RecordingReport r = analyse_recording(f.path);
    CHECK(r.segments.size() == 3);
    REQUIRE(r.experiment);
    CHECK(r.experiment->name.empty());
    CHECK(r.experiment->end.reason == "done");
    auto warned = [&r](const char* part) {
        return std::any_of(r.warnings.begin(), r.warnings.end(),
                           [part](const std::string& text) { return contains(text, part); });
    };
    CHECK(warned("no `experiment start`"));
    CHECK(warned("window end n=7"));
    CHECK(warned("experiment sideways"));
    CHECK(contains(report_text({r}), "experiment (unnamed)"));
}

TEST_CASE("report: the three files next to the recording", "[report][experiment]") {
    CHECK(report_base_path("runs/a.rec") == "runs/a.report");
    CHECK(report_base_path("runs/a.suspd") == "runs/a.report");
    CHECK(report_base_path("runs/a") == "runs/a.report");
    CHECK(report_base_path("runs/a.rec.bak") == "runs/a.rec.bak.report");

    TempDir dir("report-exp-files");
    const std::string rec = dir.path + "/bump.rec";
    const Plan p = experiment("paper-exp-bump", "bump", kThree, 1);
    write_early(rec, bench_header(), p);

    SECTION("without the figure's python: text and JSON written, the PNG's absence said") {
        const ReportFiles w = write_report_files(rec, {}, "/nonexistent/python3");
        CHECK(w.ok());
        CHECK(w.txt == dir.path + "/bump.report.txt");
        CHECK(w.json == dir.path + "/bump.report.json");
        CHECK(w.png == dir.path + "/bump.report.png");
        CHECK(w.written == std::vector<std::string>{w.txt, w.json});
        CHECK_FALSE(w.png_error.empty());
        CHECK_FALSE(exists(w.png));
        CHECK(contains(read_text(w.txt), "the paper's Table 5"));
        const auto j = nlohmann::json::parse(read_text(w.json));
        CHECK(j["recordings"][0]["experiment"]["name"] == "paper-exp-bump");
    }
    SECTION("a file that is no recording: nothing written") {
        put(dir.path + "/junk.rec", "not a recording");
        const ReportFiles w = write_report_files(dir.path + "/junk.rec", {}, "/nonexistent/python3");
        CHECK_FALSE(w.ok());
        CHECK(w.written.empty());
        CHECK_FALSE(exists(dir.path + "/junk.report.txt"));
    }
    SECTION("the live report, with the figure when matplotlib is there") {
        ReportOptions o;
        o.traces = true;
        const RecordingReport r = live(rec, bench_header(), p, o);
        if (!python_has_matplotlib()) {
            WARN("no python3 with matplotlib: the PNG itself is not checked");
            const ReportFiles w = write_report_files(r, "/nonexistent/python3");
            CHECK(w.ok());
            CHECK(exists(w.txt));
            return;
        }
        const ReportFiles w = write_report_files(r, kPython);
        INFO(w.png_error);
        CHECK(w.ok());
        REQUIRE(w.written.size() == 3);
        const auto bytes = suspd::test::read_bytes(w.png);
        REQUIRE(bytes.size() > 8);
        CHECK(bytes[1] == 'P');
        CHECK(bytes[2] == 'N');
        CHECK(bytes[3] == 'G');
        CHECK(read_text(w.json) == report_json({analyse_recording(rec)}).dump(2) + "\n");
    }
}

TEST_CASE("report command: an experiment's table printed, --save writes the files", "[report][experiment]") {
    TempDir dir("report-exp-cmd");
    const std::string rec = dir.path + "/sin.suspd";
    write_early(rec, bench_header(), experiment("paper-exp-sin", "sine", kThree, 1));
    ReportArgs a;
    a.files = {rec};
    std::string out;
    CHECK(run_report(a, out) == kExitOk);
    CHECK(contains(out, "experiment paper-exp-sin, road sine"));
    CHECK(contains(out, "the paper's Table 4"));
    CHECK_FALSE(exists(dir.path + "/sin.report.txt"));
    if (set_save(a)) {
        ::setenv("SUSPD_PYTHON", "/nonexistent/python3", 1);
        CHECK(run_report(a, out) == kExitOk);  // no figure: said, not a failure
        ::unsetenv("SUSPD_PYTHON");
        CHECK(exists(dir.path + "/sin.report.txt"));
        CHECK(exists(dir.path + "/sin.report.json"));
    } else {
        WARN("ReportArgs has no `save` yet: --save is not offered");
    }
}
