// A whole daemon pipeline on the simulated bench (config/sim.yaml), driven by RtLoop
// with a paced fake clock: deterministic, no real-time privileges needed.
#pragma once
#include <chrono>
#include <thread>

#include "suspd/config/daemon_config.hpp"
#include "suspd/control/controller_factory.hpp"
#include "suspd/daemon/backend.hpp"
#include "suspd/daemon/rt_loop.hpp"
#include "suspd/drivers/units.hpp"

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
    std::unique_ptr<drivers::Units> units;
    std::unique_ptr<control::StateEstimator> est;
    std::unique_ptr<daemon::Supervisor> sup;
    std::unique_ptr<daemon::Tick> tick;
    std::array<std::unique_ptr<control::Controller>, 3> owned;
    std::unique_ptr<daemon::Recorder> recorder;
    PacedFakeClock clock;
    std::unique_ptr<daemon::RtLoop> loop;

    explicit SimLoopRig(std::uint64_t duration_ticks) {
        cfg = config::load_daemon_config(std::string(SUSPD_SOURCE_DIR) + "/config/sim.yaml",
                                         {{"channels.zero_samples", "50"}});
        daq = daemon::make_daq(cfg, "sim");
        daq->open(cfg.channels);
        const double Ts = 1.0 / cfg.loop.rate_hz;
        units = std::make_unique<drivers::Units>(cfg.channels, daq->ai_slots());
        est = std::make_unique<control::StateEstimator>(cfg.estimator, Ts);
        sup = std::make_unique<daemon::Supervisor>(cfg.supervisor);
        tick = std::make_unique<daemon::Tick>(*daq, *units, *est, *sup, true);
        const control::ValveRange valve{cfg.channels.valve.v_min, cfg.channels.valve.v_max, cfg.channels.valve.bias_v};
        std::array<control::Controller*, 3> ctrls{};
        for (std::size_t k = 0; k < 3; ++k) {
            owned[k] = control::make_controller(static_cast<control::ControllerKind>(k), cfg.model, valve, cfg.gains, Ts);
            ctrls[k] = owned[k].get();
        }
        recorder = std::make_unique<daemon::Recorder>();
        daemon::RtLoopOptions lo;
        lo.rate_hz = cfg.loop.rate_hz;
        lo.duration_ticks = duration_ticks;
        lo.arm_when_ready = true;
        lo.fifo_priority = 0;  // no privileges needed in tests
        lo.stack_prefault_kib = 64;
        loop = std::make_unique<daemon::RtLoop>(*tick, *daq, ctrls, recorder.get(), clock, lo);
    }
};

}  // namespace suspd::test
