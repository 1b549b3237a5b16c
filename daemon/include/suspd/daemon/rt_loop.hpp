// The fixed-rate loop thread: real-time set-up, absolute deadlines, the tick, commands
// applied at tick boundaries, telemetry out through lock-free queues.
#pragma once
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

#include "suspd/control/types.hpp"
#include "suspd/daemon/histogram.hpp"
#include "suspd/daemon/loop_messages.hpp"
#include "suspd/daemon/loop_timer.hpp"
#include "suspd/daemon/recorder.hpp"
#include "suspd/daemon/rt_setup.hpp"
#include "suspd/daemon/spsc_queue.hpp"
#include "suspd/daemon/tick.hpp"

namespace suspd::daemon {

struct RtLoopOptions {
    double rate_hz = 1000.0;
    std::uint64_t duration_ticks = 0;  // 0: until stopped
    bool arm_when_ready = false;       // --arm: arm once zeroing is done
    control::ControllerKind initial = control::ControllerKind::SmcNdob;
    int fifo_priority = 80;            // 0: leave the policy alone
    std::vector<int> cpus;             // empty: leave the affinity alone
    std::size_t stack_prefault_kib = 512;
};

class RtLoop {
public:
    // \note Not real-time safe. `controllers` indexed by ControllerKind; all outlive the loop.
    RtLoop(Tick& tick, drivers::Daq& daq, std::array<control::Controller*, 3> controllers, Recorder* recorder,
           Clock& clock, const RtLoopOptions& opt);
    ~RtLoop();

    // Starts the thread, which applies its real-time set-up and then waits for go().
    // Returns the set-up report (the caller decides whether degraded is acceptable).
    RtReport start();
    void go();              // begin ticking
    void request_stop() noexcept;
    void join();

    // --- non-real-time side (one producer at a time: the caller serialises) ---
    bool post(const LoopCommand& c) noexcept { return commands_.try_push(c); }
    bool poll_reply(LoopReply& r) noexcept { return replies_.try_pop(r); }
    bool poll_snapshot(LoopSnapshot& s) noexcept { return snapshots_.try_pop(s); }

    std::uint64_t ticks() const noexcept { return ticks_.load(std::memory_order_acquire); }
    bool zeroed() const noexcept { return zeroed_.load(std::memory_order_acquire); }
    bool finished() const noexcept { return finished_.load(std::memory_order_acquire); }
    bool running() const noexcept { return running_.load(std::memory_order_acquire); }

    // After join(): the whole run's figures.
    LoopSnapshot final_snapshot() const;
    const LatencyHistogram& latency() const noexcept { return latency_; }
    const LatencyHistogram& compute() const noexcept { return compute_; }

private:
    void thread_main();
    void apply(const LoopCommand& c, std::uint64_t tick) noexcept;  // \note Real-time
    void fill_snapshot(LoopSnapshot& s) const noexcept;

    Tick& tick_;
    drivers::Daq& daq_;
    std::array<control::Controller*, 3> ctrls_;
    Recorder* recorder_;
    Clock& clock_;
    RtLoopOptions opt_;
    LoopTimer timer_;
    LatencyHistogram latency_, compute_;
    control::Gains gains_{};
    control::ControllerKind selected_;
    std::uint64_t tick_no_ = 0;

    SpscQueue<LoopCommand> commands_{64};
    SpscQueue<LoopReply> replies_{64};
    SpscQueue<LoopSnapshot> snapshots_{16};

    std::thread thread_;
    RtReport report_;
    std::atomic<int> phase_{0};  // 0 created, 1 set up (report ready), 2 go
    std::atomic<bool> stop_{false}, running_{false}, zeroed_{false}, finished_{false};
    std::atomic<std::uint64_t> ticks_{0};
};

}  // namespace suspd::daemon
