// The loop's side of the telemetry allocates nothing: Telemetry::push (a full queue
// included) and the loop ticking into a TickTee of the recorder and the telemetry.
// The hook counts the whole process, so the telemetry's own thread (which allocates its
// lines) is not running here: what is measured is what the loop's thread does.
#include <catch2/catch.hpp>

#include <filesystem>

#include "no_alloc.hpp"
#include "sim_loop_rig.hpp"
#include "suspd/config/metric_plant.hpp"
#include "suspd/realtime/tick_tee.hpp"
#include "suspd/service/telemetry.hpp"

using namespace suspd;

namespace {
daemon::TelemetryOptions options(const config::DaemonConfig& cfg) {
    daemon::TelemetryOptions o;
    o.rate_hz = cfg.loop.rate_hz;
    o.plant = config::metric_plant(cfg, "sim");
    o.weighting = cfg.metrics_weighting;
    return o;
}
}  // namespace

TEST_CASE("Telemetry::push allocates nothing, and counts what a full queue refuses", "[telemetry][no_alloc]") {
    REQUIRE(test::hook_covers_malloc());
    daemon::TelemetryOptions o;
    o.rate_hz = 1000.0;
    o.queue_ticks = 1;  // at least 1 s of ticks is taken
    daemon::TelemetryHub hub;
    daemon::Telemetry t(o, hub);
    const std::size_t cap = t.queue_capacity();
    CHECK(cap >= 1000);
    daemon::TickRecord r;
    std::size_t accepted = 0;
    test::NoAllocScope guard;
    for (std::uint64_t i = 0; i < cap + 500; ++i) {
        r.tick = i;
        accepted += t.push(r) ? 1 : 0;
    }
    const std::size_t allocs = guard.allocations();
    CHECK(allocs == 0);
    CHECK(accepted == cap);
    CHECK(t.drops() == 500);
}

TEST_CASE("the loop ticking into the recorder and the telemetry through a TickTee allocates nothing",
          "[telemetry][no_alloc]") {
    REQUIRE(test::hook_covers_malloc());
    test::SimLoopRig rig(0);
    daemon::TelemetryHub hub;
    daemon::Telemetry telemetry(options(rig.cfg), hub);
    daemon::TickTee tee(rig.recorder.get(), &telemetry);
    test::PacedFakeClock clock;
    daemon::RtLoopOptions lo;
    lo.rate_hz = rig.cfg.loop.rate_hz;
    lo.arm_when_ready = true;
    lo.fifo_priority = 0;
    lo.stack_prefault_kib = 64;
    rig.loop.reset();  // never started: this loop ticks into the tee instead
    daemon::RtLoop loop(*rig.pipe, &tee, clock, lo);

    const std::string path = (std::filesystem::temp_directory_path() / "suspd-telemetry-noalloc.rec").string();
    std::filesystem::remove(path);
    REQUIRE(rig.recorder->start(path, "{}"));
    loop.start();
    loop.go();
    while (loop.ticks() < 200) std::this_thread::sleep_for(std::chrono::milliseconds(1));

    test::NoAllocScope guard;
    const std::uint64_t t0 = loop.ticks();
    // Past the telemetry queue's capacity: its full-queue path is measured too.
    const std::uint64_t n = telemetry.queue_capacity() + 1000;
    while (loop.ticks() < t0 + n) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    const std::size_t allocs = guard.allocations();

    loop.request_stop();
    loop.join();
    rig.recorder->stop();
    std::filesystem::remove(path);
    CHECK(allocs == 0);
    CHECK(telemetry.drops() > 0);  // the queue filled (nobody drained it); the loop's count is the recorder's
    CHECK(tee.drops() == rig.recorder->drops());
}
