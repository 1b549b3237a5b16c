// A whole daemon pipeline on the simulated bench (config/sim.yaml), driven by RtLoop
// with a paced fake clock: deterministic, no real-time privileges needed.
#pragma once
#include <chrono>
#include <thread>

#include "suspd/config/daemon_config.hpp"
#include "suspd/service/backend.hpp"
#include "suspd/realtime/pipeline.hpp"
#include "suspd/realtime/rt_loop.hpp"
#include "suspd/recording/recorder.hpp"

namespace suspd::test {

// Time advances to each deadline at once; a short real pause keeps the loop from
// finishing before the test has had a chance to talk to it.
class PacedFakeClock final : public daemon::Clock {
public:
    std::int64_t now_ns() noexcept override { return t_; }
    void sleep_until(std::int64_t t) noexcept override {
        std::this_thread::sleep_for(std::chrono::microseconds(50));
        if (t > t_) t_ = t;
    }

private:
    std::int64_t t_ = 1'000'000'000;
};

struct SimLoopRig {
    config::DaemonConfig cfg;
    std::unique_ptr<drivers::Daq> daq;
    std::unique_ptr<daemon::Pipeline> pipe;
    std::unique_ptr<daemon::Recorder> recorder;
    PacedFakeClock clock;
    std::unique_ptr<daemon::RtLoop> loop;

    // `clock`: another clock to drive the loop with (stalls, frozen time); null: the paced one.
    explicit SimLoopRig(std::uint64_t duration_ticks, daemon::Clock* other_clock = nullptr) {
        cfg = config::load_daemon_config(std::string(SUSPD_SOURCE_DIR) + "/config/sim.yaml",
                                         {{"channels.zero_samples", "50"}});
        daq = daemon::make_daq(cfg, "sim");
        daq->open(cfg.channels);
        pipe = std::make_unique<daemon::Pipeline>(*daq, cfg.channels, daemon::pipeline_spec(cfg));
        recorder = std::make_unique<daemon::Recorder>();
        daemon::RtLoopOptions lo;
        lo.rate_hz = cfg.loop.rate_hz;
        lo.duration_s = static_cast<double>(duration_ticks) / cfg.loop.rate_hz;
        lo.arm_when_ready = true;
        lo.fifo_priority = 0;  // no privileges needed in tests
        lo.stack_prefault_kib = 64;
        loop = std::make_unique<daemon::RtLoop>(*pipe, recorder.get(), other_clock ? *other_clock : clock, lo);
    }
};

}  // namespace suspd::test
