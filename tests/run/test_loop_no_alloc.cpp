// The loop thread's own work around the tick (deadlines, histograms, commands applied at
// a boundary, status snapshots, telemetry push) allocates nothing: whole-heap hook.
#include <catch2/catch.hpp>
#include <filesystem>

#include "no_alloc.hpp"
#include "sim_loop_rig.hpp"

using namespace suspd;

TEST_CASE("thousands of loop iterations, with commands and telemetry, allocate nothing") {
    REQUIRE(test::hook_covers_malloc());
    test::SimLoopRig rig(0);  // until stopped
    const std::string path = (std::filesystem::temp_directory_path() / "suspd-loop-noalloc.rec").string();
    std::filesystem::remove(path);
    REQUIRE(rig.recorder->start(path, "{}"));
    rig.loop->start();  // thread creation and RT set-up allocate: before the scope
    rig.loop->go();
    while (rig.loop->ticks() < 200) std::this_thread::sleep_for(std::chrono::milliseconds(1));

    // The writer thread owns preallocated blocks; this test thread only sleeps and posts.
    test::NoAllocScope guard;
    const std::uint64_t t0 = rig.loop->ticks();
    daemon::LoopCommand c;
    c.kind = daemon::LoopCommand::Kind::SetGains;
    c.gains = rig.cfg.gains;
    c.gains.lambda = 12.0;
    c.id = 1;  // ids increase strictly (the loop claims each once)
    REQUIRE(rig.loop->post(c));
    c.kind = daemon::LoopCommand::Kind::Disarm;
    c.id = 2;
    REQUIRE(rig.loop->post(c));
    c.kind = daemon::LoopCommand::Kind::Arm;
    c.id = 3;
    REQUIRE(rig.loop->post(c));
    while (rig.loop->ticks() < t0 + 3000) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    const std::size_t allocs = guard.allocations();
    daemon::LoopReply r;
    int replies = 0;
    while (rig.loop->poll_reply(r)) replies += r.ok ? 1 : 0;

    rig.loop->request_stop();
    rig.loop->join();
    rig.recorder->stop();
    CHECK(allocs == 0);
    CHECK(replies == 3);  // the commands really ran inside the measured window
}
