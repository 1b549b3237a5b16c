// The loop against time itself: a timed run ends on time even across a stall, a stall
// while armed latches FAULT, and a request that timed out is never applied later.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <thread>

#include "sim_loop_rig.hpp"
#include "suspd/service/loop_commands.hpp"

using namespace suspd;
using daemon::FaultCause;
using daemon::LoopState;

namespace {

// Time jumps to each deadline; at `stall_at` (ns) it jumps `stall_ns` further, as if the
// process had been frozen (SIGSTOP) for that long. `hold` blocks every sleep meanwhile.
class StallingClock final : public daemon::Clock {
public:
    StallingClock(std::int64_t stall_at, std::int64_t stall_ns) : stall_at_(stall_at), stall_ns_(stall_ns) {}
    std::int64_t now_ns() noexcept override { return t_.load(); }
    void sleep_until(std::int64_t t) noexcept override {
        while (hold.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        std::this_thread::sleep_for(std::chrono::microseconds(20));
        if (t > t_.load()) t_.store(t);
        if (!stalled_ && t_.load() >= stall_at_) {
            stalled_ = true;
            t_.store(t_.load() + stall_ns_);
        }
    }
    std::atomic<bool> hold{false};

private:
    std::atomic<std::int64_t> t_{1'000'000'000};
    std::int64_t stall_at_, stall_ns_;
    bool stalled_ = false;
};

void wait_ticks(daemon::RtLoop& loop, std::uint64_t n) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (loop.ticks() < n && std::chrono::steady_clock::now() < end)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    REQUIRE(loop.ticks() >= n);
}

}  // namespace

TEST_CASE("a 3 s run with a 1.5 s stall in it ends after 3 s, and the stall while ARMED latched FAULT") {
    // Armed after 50 zeroing ticks; the stall begins 0.4 s after the start.
    StallingClock clock(1'000'000'000 + 400'000'000, 1'500'000'000);
    test::SimLoopRig rig(3000, &clock);
    rig.loop->start();
    rig.loop->go();
    rig.loop->join();
    CHECK(rig.loop->finished());
    const daemon::LoopSnapshot s = rig.loop->final_snapshot();
    // About 1500 of the 3000 slots went by in the stall: the run did not last 4.5 s.
    CHECK(s.missed >= 1499);
    CHECK(s.tick <= 3000 - 1499);
    CHECK(s.state == LoopState::Fault);
    CHECK(s.fault == FaultCause::Stall);
}

TEST_CASE("a request the loop did not answer in time is withdrawn: it never lands when the loop resumes") {
    StallingClock clock(INT64_MAX, 0);
    test::SimLoopRig rig(1'000'000, &clock);
    rig.loop->start();
    rig.loop->go();
    daemon::LoopCommands ctl(*rig.loop, *rig.recorder, rig.cfg, "{}");
    wait_ticks(*rig.loop, 100);  // armed after zeroing (arm_when_ready)
    REQUIRE(ctl.disarm().ok);
    clock.hold = true;  // the loop freezes in its next sleep
    for (std::uint64_t seen = 0; seen != rig.loop->ticks();) {  // until it really stands still
        seen = rig.loop->ticks();
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const daemon::Reply r = ctl.arm();
    CHECK_FALSE(r.ok);
    CHECK_THAT(r.error, Catch::Contains("withdrawn"));
    clock.hold = false;
    const std::uint64_t resumed = rig.loop->ticks();
    wait_ticks(*rig.loop, resumed + 200);
    CHECK(ctl.refresh().state == LoopState::Idle);  // the stale arm was never applied
    CHECK(ctl.arm().ok);                            // and a fresh one is
    rig.loop->request_stop();
    rig.loop->join();
}
