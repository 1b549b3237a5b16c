// `suspctl experiment start FILE` on the running daemon (sim backend, config/sim.yaml, whose
// channel map has the road servo): the experiment runs in the loop, status follows it, its
// marks land in its own recording in order, a stop (or SIGTERM) mid-run brings the road home,
// and what an experiment forbids is refused while it runs.
#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

#include "daemon_process.hpp"
#include "suspd/realtime/experiment_marks.hpp"

using namespace suspd;
using namespace suspd::test_process;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kData = std::string(SUSPD_SOURCE_DIR) + "/tests/run/data/";
const std::string kExperiment = kData + "short-exp.yaml";

struct Ctl {
    int code = -1;
    std::string out, err;
};

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// suspctl with stdout and stderr apart (status prints the JSON on one, a line on the other).
Ctl suspctl(const std::string& sock, std::vector<std::string> words) {
    const std::string out = (Daemon::dir() / "exp-suspctl.out").string();
    const std::string err = (Daemon::dir() / "exp-suspctl.err").string();
    std::vector<std::string> args = {SUSPCTL_BIN, "--socket", sock, "--timeout", "10000"};
    args.insert(args.end(), words.begin(), words.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    REQUIRE(rc == 0);
    int st = 0;
    ::waitpid(pid, &st, 0);
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(out), slurp(err)};
}

json status(const std::string& sock) {
    daemon::ControlClient c(sock, std::chrono::seconds(5));
    const daemon::Reply r = daemon::parse_reply(c.request(R"({"cmd":"status"})"));
    REQUIRE(r.ok);
    return r.data;
}

// Polls status until `done` holds for it (at most `seconds`); every status seen goes to `seen`.
std::optional<json> wait_status(const std::string& sock, const std::function<bool(const json&)>& done,
                                std::vector<json>* seen = nullptr, double seconds = 120) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
        json s = status(sock);
        if (seen != nullptr) seen->push_back(s);
        if (done(s)) return s;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return std::nullopt;
}

// The experiment has ended, the road is home and its recording is closed.
bool finished(const json& s) {
    const json& e = s["experiment"];
    return !e["active"].get<bool>() && e["end"].is_object() && s["road_cmd"] == 0.0 && s["recording"].is_null();
}

bool in_window(const json& s) {
    const json& e = s["experiment"];
    return e["active"].get<bool>() && e["phase"] == "window" && s["road_cmd"].get<double>() != 0.0;
}

// The recording's experiment marks, in the order they were written.
std::vector<daemon::Mark> marks_of(const Read& r, std::vector<std::uint64_t>* ticks = nullptr) {
    std::vector<daemon::Mark> out;
    for (const auto& e : r.events) {
        if (e.kind != daemon::EventKind::Experiment) continue;
        const auto m = daemon::parse_mark(daemon::event_text(e));
        REQUIRE(m.has_value());
        out.push_back(*m);
        if (ticks != nullptr) ticks->push_back(e.tick);
    }
    return out;
}

std::string kinds(const std::vector<daemon::Mark>& ms) {
    std::string s;
    for (const auto& m : ms) {
        switch (m.kind) {
            case daemon::MarkKind::ExperimentStart: s += "E+ "; break;
            case daemon::MarkKind::SegmentStart: s += "S" + std::to_string(m.n) + "+ "; break;
            case daemon::MarkKind::WindowStart: s += "W" + std::to_string(m.n) + "+ "; break;
            case daemon::MarkKind::WindowEnd: s += "W" + std::to_string(m.n) + "- "; break;
            case daemon::MarkKind::SegmentEnd: s += "S" + std::to_string(m.n) + "- "; break;
            case daemon::MarkKind::ExperimentEnd: s += "E-" + m.reason + " "; break;
        }
    }
    return s;
}

struct ExperimentDaemon {
    fs::path recs;
    std::string sock;
    Daemon d;
    explicit ExperimentDaemon(const std::string& name)
        : recs(Daemon::dir() / ("recs-" + name)),
          sock((Daemon::dir() / (name + ".sock")).string()),
          d(name, {"--set", "recording.dir=" + (fs::create_directories(recs), recs.string())}) {}
};

}  // namespace

TEST_CASE("experiment start runs the file in the loop: status follows it, its recording holds the marks in order") {
    ExperimentDaemon x("exp");
    REQUIRE(x.d.wait_log("READY"));
    // What the bench cannot run is refused with the loader's or the planner's reason.
    const Ctl unknown = suspctl(x.sock, {"experiment", "start", "no-such-experiment"});
    CHECK(unknown.code == 1);
    CHECK_THAT(unknown.err, Catch::Contains("unknown experiment 'no-such-experiment'; known: "));
    CHECK_THAT(unknown.err, Catch::Contains("paper-exp-bump"));
    const Ctl stroke = suspctl(x.sock, {"experiment", "start", kData + "exp-beyond-stroke.yaml"});
    CHECK(stroke.code == 1);
    CHECK_THAT(stroke.err, Catch::Contains("experiment beyond-stroke: the road (sine) reaches "));
    CHECK_THAT(stroke.err, Catch::Contains("beyond the road servo's stroke of 0.04 m (channels.road_servo.stroke) (" +
                                           kData + "exp-beyond-stroke.yaml)"));
    REQUIRE(fs::is_empty(x.recs));  // refusals record nothing

    const Ctl start = suspctl(x.sock, {"experiment", "start", kExperiment});
    INFO(start.err);
    REQUIRE(start.code == 0);
    const json started = json::parse(start.out);
    CHECK(started["name"] == "short-exp");
    CHECK(started["segments"] == 2);
    const std::string rec = started["recording"];
    CHECK(fs::path(rec).parent_path() == x.recs);
    CHECK_THAT(fs::path(rec).filename().string(), Catch::Matches("short-exp-[0-9]{8}T[0-9]{6}Z\\.rec"));
    CHECK(started["gains"]["lambda"] == 11.0);  // the experiment's gains_file

    // While it runs: a second start, arm and controller are refused, the recording stays.
    const Ctl again = suspctl(x.sock, {"experiment", "start", kExperiment});
    CHECK(again.code == 1);
    CHECK_THAT(again.err, Catch::Contains("experiment short-exp is running: experiment stop first"));
    const Ctl arm = suspctl(x.sock, {"arm"});
    CHECK(arm.code == 1);
    CHECK_THAT(arm.err, Catch::Contains("an experiment is running"));
    const Ctl stop_rec = suspctl(x.sock, {"record", "stop"});
    CHECK(stop_rec.code == 1);
    CHECK_THAT(stop_rec.err, Catch::Contains("records into " + rec + ": experiment stop first"));

    // suspctl status: the JSON on stdout, the progress in a line on stderr.
    REQUIRE(wait_status(x.sock, in_window));
    const Ctl st = suspctl(x.sock, {"status"});
    REQUIRE(st.code == 0);
    CHECK(json::parse(st.out)["experiment"]["name"] == "short-exp");
    CHECK_THAT(st.err, Catch::Matches("experiment short-exp: segment [12]/2, rep 1, (passive|smc-ndob), [a-z-]+ "
                                      "[0-9]+%; progress [0-9]+%\n"));

    std::vector<json> seen;
    const auto end = wait_status(x.sock, finished, &seen);
    INFO(x.d.log_text());
    REQUIRE(end);
    const json& e = (*end)["experiment"];
    CHECK(e["end"]["reason"] == "done");
    CHECK(e["end"]["fault"].is_null());
    CHECK(e["name"] == "short-exp");
    CHECK(e["file"] == kExperiment);
    CHECK(e["recording"] == rec);
    // The end report, made by `suspd run` (the code of `suspd report --save`) off the loop,
    // from the closed recording, saved next to it.
    const auto reported = wait_status(x.sock, [](const json& s) {
        return s["experiment"]["report"]["state"] != "pending";
    });
    REQUIRE(reported);
    const json& rep = (*reported)["experiment"]["report"];
    INFO(rep.dump());
    CHECK(rep["state"] == "done");
    bool txt = false, js = false;
    for (const json& f : rep["files"]) {
        const std::string p = f.get<std::string>();
        CHECK(fs::exists(p));
        txt = txt || (p.size() > 11 && p.compare(p.size() - 11, 11, ".report.txt") == 0);
        js = js || (p.size() > 12 && p.compare(p.size() - 12, 12, ".report.json") == 0);
    }
    CHECK(txt);
    CHECK(js);
    CHECK((*end)["state"] == "IDLE");
    CHECK((*end)["road_servo"] == true);
    CHECK((*end)["gains"]["lambda"] == 11.0);
    // Status showed each segment, its controller, and a progress that only grew.
    bool seg1 = false, seg2 = false;
    double last = 0.0;
    for (const json& s : seen) {
        const json& p = s["experiment"];
        if (!p["active"].get<bool>()) continue;
        CHECK(p["segments"] == 2);
        seg1 = seg1 || (p["segment"] == 1 && p["controller"] == "passive");
        seg2 = seg2 || (p["segment"] == 2 && p["controller"] == "smc-ndob");
        CHECK(p["progress"].get<double>() >= last);
        CHECK(p["progress"].get<double>() <= 1.0);
        CHECK(p["phase_progress"].get<double>() >= 0.0);
        CHECK(p["phase_progress"].get<double>() <= 1.0);
        last = p["progress"].get<double>();
    }
    CHECK(seg1);
    CHECK(seg2);
    CHECK(last > 0.0);
    ::kill(x.d.pid, SIGTERM);
    CHECK(WEXITSTATUS(x.d.wait_exit()) == 0);

    const Read r = read_recording(rec);
    CHECK(r.status.tail == daemon::TailState::Clean);
    std::vector<std::uint64_t> ticks;
    const auto ms = marks_of(r, &ticks);
    CHECK(kinds(ms) == "E+ S1+ W1+ W1- S1- S2+ W2+ W2- S2- E-done ");
    CHECK(std::is_sorted(ticks.begin(), ticks.end()));
    REQUIRE(ms.size() == 10);
    CHECK(ms[0].name == "short-exp");
    CHECK(ms[1].controller == "passive");
    CHECK(ms[1].road == "sine");
    CHECK(ms[5].controller == "smc-ndob");
    // Each window holds 2 s of ticks at 1 kHz (missed slots on a loaded machine aside).
    CHECK(ticks[3] - ticks[2] == 2000);
    CHECK(ticks[7] - ticks[6] == 2000);
    // The road moved in the windows, and the recording ends with it at rest.
    double peak = 0.0;
    for (const auto& t : r.ticks)
        if (t.tick >= ticks[2] && t.tick < ticks[3]) peak = std::max(peak, std::abs(t.road_cmd));
    CHECK(peak == Approx(0.005).margin(0.0005));
    REQUIRE_FALSE(r.ticks.empty());
    CHECK(r.ticks.back().road_cmd == 0.0);
    daemon::RecordingReader rd;
    REQUIRE(rd.open(rec));
    const json h = json::parse(rd.header_json());
    CHECK(h["experiment"]["name"] == "short-exp");
    CHECK(h["experiment"]["file"] == kExperiment);
    CHECK_THAT(h["experiment"]["text"].get<std::string>(), Catch::Contains("short-exp-gains.yaml"));
    CHECK(h["gains"]["lambda"] == 11.0);
}

TEST_CASE("experiment stop mid-run ends it \"stopped\", the road ramps back to 0 and the recording closes") {
    ExperimentDaemon x("expstop");
    REQUIRE(x.d.wait_log("READY"));
    const Ctl start = suspctl(x.sock, {"experiment", "start", kExperiment});
    INFO(start.err);
    REQUIRE(start.code == 0);
    const std::string rec = json::parse(start.out)["recording"];
    REQUIRE(wait_status(x.sock, in_window));
    const Ctl stop = suspctl(x.sock, {"experiment", "stop"});
    INFO(stop.err);
    CHECK(stop.code == 0);
    const auto end = wait_status(x.sock, finished);
    INFO(x.d.log_text());
    REQUIRE(end);
    CHECK((*end)["experiment"]["end"]["reason"] == "stopped");
    CHECK((*end)["road_cmd"] == 0.0);
    CHECK((*end)["state"] == "IDLE");
    // Nothing runs any more: a second stop is refused, saying so.
    const Ctl none = suspctl(x.sock, {"experiment", "stop"});
    CHECK(none.code == 1);
    CHECK_THAT(none.err, Catch::Contains("no experiment is running"));
    ::kill(x.d.pid, SIGTERM);
    CHECK(WEXITSTATUS(x.d.wait_exit()) == 0);

    const Read r = read_recording(rec);
    CHECK(r.status.tail == daemon::TailState::Clean);
    const auto ms = marks_of(r);
    const std::string k = kinds(ms);
    // Stopped in (or soon after) a window: the window is closed, then the experiment ends.
    CHECK_THAT(k, Catch::StartsWith("E+ S1+ W1+ W1- ") && Catch::EndsWith(" E-stopped "));
    CHECK_THAT(k, !Catch::Contains("E-done"));
    REQUIRE_FALSE(ms.empty());
    CHECK(ms.back().n >= 1);
    REQUIRE_FALSE(r.ticks.empty());
    CHECK(r.ticks.back().road_cmd == 0.0);
    CHECK(r.ticks.back().state != daemon::LoopState::Armed);
}

TEST_CASE("SIGTERM mid-experiment: the loop ends it, its end mark reaches the recording, the road and valve at rest") {
    ExperimentDaemon x("expterm");
    REQUIRE(x.d.wait_log("READY"));
    const Ctl start = suspctl(x.sock, {"experiment", "start", kExperiment});
    INFO(start.err);
    REQUIRE(start.code == 0);
    const std::string rec = json::parse(start.out)["recording"];
    REQUIRE(wait_status(x.sock, in_window));
    ::kill(x.d.pid, SIGTERM);
    const int st = x.d.wait_exit();
    INFO(x.d.log_text());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 0);
    CHECK_THAT(x.d.log_text(), Catch::Contains("experiment short-exp ended as the daemon stopped: stopped"));

    const Read r = read_recording(rec);
    CHECK(r.status.tail == daemon::TailState::Clean);
    const auto ms = marks_of(r);
    REQUIRE_FALSE(ms.empty());
    CHECK(ms.back().kind == daemon::MarkKind::ExperimentEnd);
    CHECK(ms.back().reason == "stopped");
    REQUIRE_FALSE(r.ticks.empty());
    CHECK(r.ticks.back().road_cmd == 0.0);
    CHECK(r.ticks.back().u_out == Approx(5.0).margin(20.0 / 65535));  // the valve's safe voltage
}
