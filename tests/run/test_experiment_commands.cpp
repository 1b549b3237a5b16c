// LoopCommands' experiment side against a real loop on the simulated bench (a paced fake
// clock, so the run is fast and needs no privileges): the end is found by pump(), the
// experiment's own recording is closed before the report maker reads it, and the report's
// outcome (done, failed, none) shows in status; a start while the last one is still being
// finished is refused.
#include <catch2/catch.hpp>

#include <filesystem>
#include <future>

#include "sim_loop_rig.hpp"
#include "suspd/realtime/experiment_marks.hpp"
#include "suspd/recording/recording.hpp"
#include "suspd/service/loop_commands.hpp"

using namespace suspd;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kExperiment = std::string(SUSPD_SOURCE_DIR) + "/tests/run/data/short-exp.yaml";

// The daemon's pipeline and loop, IDLE once zeroed (an experiment starts from IDLE), its
// recordings in a fresh directory.
struct Rig {
    fs::path dir;
    config::DaemonConfig cfg;
    std::unique_ptr<drivers::Daq> daq;
    std::unique_ptr<daemon::Pipeline> pipe;
    daemon::Recorder recorder;
    test::PacedFakeClock clock;
    std::unique_ptr<daemon::RtLoop> loop;

    explicit Rig(const std::string& name) : dir(fs::temp_directory_path() / "suspd-run-tests" / name) {
        fs::remove_all(dir);
        fs::create_directories(dir);
        cfg = config::load_daemon_config(std::string(SUSPD_SOURCE_DIR) + "/config/sim.yaml",
                                         {{"channels.zero_samples", "50"}, {"recording.dir", dir.string()}});
        daq = daemon::make_daq(cfg, "sim");
        daq->open(cfg.channels);
        pipe = std::make_unique<daemon::Pipeline>(*daq, cfg.channels, daemon::pipeline_spec(cfg));
        daemon::RtLoopOptions lo;
        lo.rate_hz = cfg.loop.rate_hz;
        lo.fifo_priority = 0;
        lo.stack_prefault_kib = 64;
        loop = std::make_unique<daemon::RtLoop>(*pipe, &recorder, clock, lo);
        loop->start();
        loop->go();
    }
    ~Rig() {
        loop->request_stop();
        loop->join();
        recorder.stop();
    }
};

// Pumps (as the daemon's main thread does) until status satisfies `done`.
json pump_until(daemon::LoopCommands& ctl, const std::function<bool(const json&)>& done) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < end) {
        ctl.pump();
        json s = ctl.status().data;
        if (done(s)) return s;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    FAIL("status never got there");
    return {};
}

void wait_zeroed(const daemon::RtLoop& loop) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!loop.zeroed() && std::chrono::steady_clock::now() < end)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    REQUIRE(loop.zeroed());
}

bool report_settled(const json& s) {
    const std::string st = s["experiment"]["report"]["state"];
    return !s["experiment"]["active"].get<bool>() && st != "pending" && s["recording"].is_null();
}

}  // namespace

TEST_CASE("the end report is made from the experiment's closed recording, on its own thread") {
    Rig rig("exp-report");
    daemon::LoopCommands ctl(*rig.loop, rig.recorder, rig.cfg, "{}");
    std::string given;
    std::size_t marks = 0;
    bool ended_clean = false;
    ctl.set_report_maker([&](const std::string& rec) {
        // The recording is closed by now: it reads to its end, the experiment's end mark in it.
        given = rec;
        daemon::RecordingReader rd;
        if (!rd.open(rec)) throw std::runtime_error(rd.error());
        const auto st = rd.for_each([](const daemon::TickRecord&) {},
                                    [&](const daemon::EventRecord& e) {
                                        if (e.kind == daemon::EventKind::Experiment) ++marks;
                                    });
        ended_clean = st.tail == daemon::TailState::Clean;
        return std::vector<std::string>{rec + ".txt", rec + ".png"};
    });
    wait_zeroed(*rig.loop);
    const daemon::Reply r = ctl.experiment_start(kExperiment, {"test"});
    INFO(r.error);
    REQUIRE(r.ok);
    const std::string rec = r.data["recording"];
    CHECK(fs::path(rec).parent_path() == rig.dir);
    CHECK(ctl.status().data["experiment"]["report"]["state"] == "pending");

    const json s = pump_until(ctl, report_settled);
    const json& rep = s["experiment"]["report"];
    CHECK(rep["state"] == "done");
    CHECK(rep["files"] == json::array({rec + ".txt", rec + ".png"}));
    CHECK(rep["error"].is_null());
    CHECK(s["experiment"]["end"]["reason"] == "done");
    CHECK(given == rec);
    CHECK(ended_clean);
    CHECK(marks == 10);  // experiment, 2 x (segment, window start, window end, segment end), end
}

TEST_CASE("a report that fails says why; with no report maker status says none") {
    Rig rig("exp-noreport");
    daemon::LoopCommands ctl(*rig.loop, rig.recorder, rig.cfg, "{}");
    wait_zeroed(*rig.loop);
    SECTION("the maker throws: failed, with its message") {
        ctl.set_report_maker([](const std::string&) -> std::vector<std::string> {
            throw std::runtime_error("no window of passive in the recording");
        });
        REQUIRE(ctl.experiment_start(kExperiment).ok);
        const json s = pump_until(ctl, report_settled);
        CHECK(s["experiment"]["report"]["state"] == "failed");
        CHECK(s["experiment"]["report"]["error"] == "no window of passive in the recording");
    }
    SECTION("no maker: none, and the recording still closed") {
        const daemon::Reply r = ctl.experiment_start(kExperiment);
        REQUIRE(r.ok);
        CHECK(ctl.status().data["experiment"]["report"]["state"] == "none");
        const json s = pump_until(ctl, report_settled);
        CHECK(s["experiment"]["report"]["state"] == "none");
        CHECK_THAT(s["experiment"]["report"]["error"].get<std::string>(),
                   Catch::Contains("suspd report " + r.data["recording"].get<std::string>()));
        CHECK(s["recording"].is_null());
    }
}

TEST_CASE("no experiment starts while the last one's report is still being made") {
    Rig rig("exp-busy");
    daemon::LoopCommands ctl(*rig.loop, rig.recorder, rig.cfg, "{}");
    std::promise<void> release;
    std::shared_future<void> released = release.get_future().share();
    ctl.set_report_maker([released](const std::string& rec) {
        released.wait();
        return std::vector<std::string>{rec + ".txt"};
    });
    wait_zeroed(*rig.loop);
    REQUIRE(ctl.experiment_start(kExperiment).ok);
    pump_until(ctl, [](const json& s) { return !s["experiment"]["active"].get<bool>() && s["recording"].is_null(); });
    CHECK(ctl.status().data["experiment"]["report"]["state"] == "pending");
    const daemon::Reply busy = ctl.experiment_start(kExperiment);
    CHECK_FALSE(busy.ok);
    CHECK(busy.error == "experiment short-exp is still being finished (its recording and report); try again shortly");
    release.set_value();
    pump_until(ctl, report_settled);
    const daemon::Reply again = ctl.experiment_start(kExperiment);
    INFO(again.error);
    CHECK(again.ok);
    CHECK(ctl.experiment_stop().ok);
}
