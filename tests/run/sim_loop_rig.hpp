// A whole daemon pipeline on the simulated bench (config/sim.yaml), driven by RtLoop
// with a paced fake clock: deterministic, no real-time privileges needed.
#pragma once
#include <chrono>
#include <thread>

#include "suspd/config/daemon_config.hpp"
#include "suspd/daemon/backend.hpp"
#include "suspd/daemon/pipeline.hpp"
#include "suspd/daemon/rt_loop.hpp"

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

    explicit SimLoopRig(std::uint64_t duration_ticks) {
        cfg = config::load_daemon_config(std::string(SUSPD_SOURCE_DIR) + "/config/sim.yaml",
                                         {{"channels.zero_samples", "50"}});
        daq = daemon::make_daq(cfg, "sim");
        daq->open(cfg.channels);
        daemon::PipelineSpec spec;
        spec.rate_hz = cfg.loop.rate_hz;
        spec.estimator = cfg.estimator;
        spec.supervisor = cfg.supervisor;
        spec.model = cfg.model;
        spec.gains = cfg.gains;
        pipe = std::make_unique<daemon::Pipeline>(*daq, cfg.channels, spec);
        recorder = std::make_unique<daemon::Recorder>();
        daemon::RtLoopOptions lo;
        lo.rate_hz = cfg.loop.rate_hz;
        lo.duration_ticks = duration_ticks;
        lo.arm_when_ready = true;
        lo.fifo_priority = 0;  // no privileges needed in tests
        lo.stack_prefault_kib = 64;
        loop = std::make_unique<daemon::RtLoop>(pipe->tick(), *daq, pipe->controllers(), recorder.get(), clock, lo);
    }
};

}  // namespace suspd::test
