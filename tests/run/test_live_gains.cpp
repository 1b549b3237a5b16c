// Live gain changes (socket or SIGHUP): validated off the loop, applied at a tick
// boundary, recorded with that tick; a rejected change keeps the old gains.
#include <catch2/catch.hpp>
#include <filesystem>
#include <map>

#include "sim_loop_rig.hpp"
#include "suspd/service/loop_commands.hpp"
#include "suspd/recording/recording.hpp"

using namespace suspd;

namespace {
std::string tmp(const std::string& name) {
    const auto d = std::filesystem::temp_directory_path() / "suspd-run-tests";
    std::filesystem::create_directories(d);
    const auto p = d / name;
    std::filesystem::remove(p);
    return p.string();
}

std::vector<daemon::TickRecord> read_ticks(const std::string& path, std::vector<daemon::EventRecord>* events) {
    daemon::RecordingReader rd;
    REQUIRE(rd.open(path));
    std::vector<daemon::TickRecord> out;
    rd.for_each([&](const daemon::TickRecord& r) { out.push_back(r); },
                [&](const daemon::EventRecord& e) {
                    if (events) events->push_back(e);
                });
    REQUIRE(rd.status().tail == daemon::TailState::Clean);
    return out;
}

void wait_ticks(const daemon::RtLoop& loop, std::uint64_t n) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (loop.ticks() < n && std::chrono::steady_clock::now() < end)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    REQUIRE(loop.ticks() >= n);
}
}  // namespace

TEST_CASE("a socket gain change takes effect exactly at the tick the loop reports and records") {
    constexpr std::uint64_t kTicks = 1500;
    // Reference run: the same loop, no change.
    const std::string ref_path = tmp("ref.rec");
    {
        test::SimLoopRig ref(kTicks);
        REQUIRE(ref.recorder->start(ref_path, "{}"));
        ref.loop->start();
        ref.loop->go();
        ref.loop->join();
        ref.recorder->stop();
    }
    const std::string path = tmp("changed.rec");
    std::uint64_t applied = 0;
    {
        test::SimLoopRig rig(kTicks);
        REQUIRE(rig.recorder->start(path, "{}"));
        rig.loop->start();
        rig.loop->go();
        daemon::LoopCommands ctl(*rig.loop, *rig.recorder, rig.cfg, "{}");
        wait_ticks(*rig.loop, 400);  // armed after 50 zeroing ticks
        const daemon::Reply r = ctl.gains_set({{"lambda", "18"}, {"eta", "12"}});
        REQUIRE(r.ok);
        applied = r.data["tick"].get<std::uint64_t>();
        CHECK(r.data["gains"]["lambda"].get<double>() == 18.0);
        rig.loop->join();
        rig.recorder->stop();
    }
    std::vector<daemon::EventRecord> events;
    const auto a = read_ticks(ref_path, nullptr);
    const auto b = read_ticks(path, &events);
    REQUIRE(a.size() == kTicks);
    REQUIRE(b.size() == kTicks);
    REQUIRE(applied > 50);
    REQUIRE(applied < kTicks);
    // Before the change the runs are identical, tick for tick...
    for (std::uint64_t k = 0; k < applied; ++k) {
        INFO("tick " << k);
        REQUIRE(b[k].S == a[k].S);
        REQUIRE(b[k].u_cmd == a[k].u_cmd);
    }
    // ...and at the reported tick S = lambda e1 + e2 + d1hat (Eq. 26) already uses lambda = 18.
    CHECK(b[applied].S != a[applied].S);
    // The recording says so, with that tick number.
    bool found = false;
    for (const auto& e : events) {
        if (e.kind == daemon::EventKind::GainChange) {
            found = true;
            CHECK(e.tick == applied);
            CHECK_THAT(std::string(daemon::event_text(e)), Catch::StartsWith("lambda=18 eta=12 "));
            // ...and who asked (the socket gives "uid U pid P"; a direct call is "local").
            CHECK_THAT(std::string(daemon::event_text(e)), Catch::Contains("<- local: gains set"));
        }
    }
    CHECK(found);
}

TEST_CASE("an invalid gain change is rejected with its reason and changes nothing") {
    test::SimLoopRig rig(3000);
    const std::string path = tmp("rejected.rec");
    REQUIRE(rig.recorder->start(path, "{}"));
    rig.loop->start();
    rig.loop->go();
    daemon::LoopCommands ctl(*rig.loop, *rig.recorder, rig.cfg, "{}");
    wait_ticks(*rig.loop, 100);
    const daemon::Reply bad = ctl.gains_set({{"lambda", "-3"}});
    CHECK_FALSE(bad.ok);
    CHECK_THAT(bad.error, Catch::Contains("old gains kept") && Catch::Contains("lambda: -3 is out of range; allowed (0, 200]"));
    const daemon::Reply typo = ctl.gains_set({{"lamda", "3"}});
    CHECK_FALSE(typo.ok);
    CHECK_THAT(typo.error, Catch::Contains("did you mean 'lambda'"));
    const daemon::Reply missing = ctl.gains_load("/nonexistent/gains.yaml");
    CHECK_FALSE(missing.ok);
    CHECK_THAT(missing.error, Catch::Contains("cannot open file"));
    wait_ticks(*rig.loop, 300);
    const daemon::Reply st = ctl.status();
    CHECK(st.data["gains"]["lambda"].get<double>() == rig.cfg.gains.lambda);
    CHECK(st.data["gains"]["eta"].get<double>() == rig.cfg.gains.eta);
    rig.loop->request_stop();
    rig.loop->join();
    rig.recorder->stop();
    std::vector<daemon::EventRecord> events;
    read_ticks(path, &events);
    for (const auto& e : events) CHECK(e.kind != daemon::EventKind::GainChange);
}

TEST_CASE("two partial gains set calls back to back both hold: the second does not revert the first") {
    // The second call used to merge into the gains of the last 100 ms status snapshot,
    // which did not yet hold the first change.
    test::SimLoopRig rig(100000);
    rig.loop->start();
    rig.loop->go();
    daemon::LoopCommands ctl(*rig.loop, *rig.recorder, rig.cfg, "{}");
    wait_ticks(*rig.loop, 100);
    REQUIRE(ctl.gains_set({{"lambda", "18"}}).ok);
    const daemon::Reply second = ctl.gains_set({{"eta", "12"}});
    REQUIRE(second.ok);
    CHECK(second.data["gains"]["lambda"].get<double>() == 18.0);
    const daemon::Reply st = ctl.status();
    CHECK(st.data["gains"]["lambda"].get<double>() == 18.0);
    CHECK(st.data["gains"]["eta"].get<double>() == 12.0);
    rig.loop->request_stop();
    rig.loop->join();
    // The loop's controllers hold both too.
    CHECK(rig.pipe->gains().lambda == 18.0);
    CHECK(rig.pipe->gains().eta == 12.0);
    CHECK(rig.pipe->controller(control::ControllerKind::Smc)->gains().lambda == 18.0);
}

TEST_CASE("while ARMED a gain step beyond a factor of 2 is refused, in IDLE it is applied") {
    test::SimLoopRig rig(100000);
    rig.loop->start();
    rig.loop->go();
    daemon::LoopCommands ctl(*rig.loop, *rig.recorder, rig.cfg, "{}");
    wait_ticks(*rig.loop, 100);  // armed (arm_when_ready)
    const daemon::Reply big = ctl.gains_set({{"lambda", "25"}});  // 10 -> 25
    CHECK_FALSE(big.ok);
    CHECK_THAT(big.error, Catch::Contains("at most 2x per step"));
    CHECK_FALSE(ctl.gains_set({{"switching", "sign"}}).ok);
    CHECK(ctl.gains().lambda == rig.cfg.gains.lambda);  // nothing changed
    CHECK(ctl.gains_set({{"lambda", "18"}}).ok);        // steps are fine
    CHECK(ctl.gains_set({{"lambda", "25"}}).ok);
    CHECK(ctl.disarm().ok);
    CHECK(ctl.gains_set({{"lambda", "100"}}).ok);       // IDLE: any valid gain
    rig.loop->request_stop();
    rig.loop->join();
    CHECK(rig.pipe->gains().lambda == 100.0);
}

TEST_CASE("the controller can be changed in IDLE only, and arm/disarm/reset answer honestly") {
    test::SimLoopRig rig(100000);
    rig.loop->start();
    rig.loop->go();
    daemon::LoopCommands ctl(*rig.loop, *rig.recorder, rig.cfg, "{}");
    wait_ticks(*rig.loop, 100);  // armed (arm_when_ready)
    CHECK_THAT(ctl.controller("smc").error, Catch::Contains("IDLE only"));
    CHECK_FALSE(ctl.reset().ok);  // not in FAULT
    CHECK(ctl.disarm().ok);
    CHECK(ctl.controller("smc").ok);
    CHECK_FALSE(ctl.controller("lqr").ok);
    CHECK(ctl.arm().ok);
    CHECK_THAT(ctl.arm().error, Catch::Contains("already armed"));
    wait_ticks(*rig.loop, 300);
    const auto st = ctl.status();
    CHECK(st.data["controller"] == "smc");
    CHECK(st.data["state"] == "ARMED");
    rig.loop->request_stop();
    rig.loop->join();
}
