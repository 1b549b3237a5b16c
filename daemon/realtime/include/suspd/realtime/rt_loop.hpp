// The fixed-rate loop thread: real-time set-up, absolute deadlines, the tick, commands
// applied at tick boundaries, telemetry out through lock-free queues.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

#include "suspd/control/types.hpp"
#include "suspd/realtime/histogram.hpp"
#include "suspd/realtime/loop_messages.hpp"
#include "suspd/realtime/loop_timer.hpp"
#include "suspd/realtime/pipeline.hpp"
#include "suspd/realtime/rt_setup.hpp"
#include "suspd/realtime/spsc_queue.hpp"
#include "suspd/realtime/tick_sink.hpp"

namespace suspd::daemon {

struct RtLoopOptions {
    double rate_hz = 1000.0;
    double duration_s = 0.0;           // wall time from the first tick; 0: until stopped
    bool arm_when_ready = false;       // --arm: arm once zeroing is done (the pipeline's selection)
    int fifo_priority = 80;            // 0: leave the policy alone
    std::vector<int> cpus;             // empty: leave the affinity alone
    std::size_t stack_prefault_kib = 512;
};

class RtLoop {
public:
    // \note Not real-time safe. `pipe`, `sink` (may be null) and `clock` outlive the loop.
    RtLoop(Pipeline& pipe, TickSink* sink, Clock& clock, const RtLoopOptions& opt);
    ~RtLoop();

    // Starts the thread, which applies its real-time set-up and then waits for go().
    // Returns the set-up report (the caller decides whether degraded is acceptable).
    RtReport start();
    void go();              // begin ticking
    void request_stop() noexcept;
    void join();

    // --- non-real-time side (one producer at a time: the caller serialises) ---
    // Commands carry strictly increasing ids from 1 (each is claimed once; 0 never is).
    bool post(const LoopCommand& c) noexcept { return commands_.try_push(c); }
    // Withdraws command `id`, whose caller gave up waiting: true if the loop had not taken it
    // (it never will), false if it already has (its reply is coming). Either the loop or
    // this call claims an id, never both.
    bool withdraw(std::uint64_t id) noexcept { return claim(id); }
    bool poll_reply(LoopReply& r) noexcept { return replies_.try_pop(r); }
    bool poll_snapshot(LoopSnapshot& s) noexcept { return snapshots_.try_pop(s); }
    // The experiment's marks, in tick order (one consumer: whoever records events).
    bool poll_mark(LoopMark& m) noexcept { return marks_.try_pop(m); }
    std::uint64_t mark_drops() const noexcept { return mark_drops_.load(std::memory_order_relaxed); }
    // False once the loop has let go of the last experiment's plan (its owner may free it).
    bool experiment_active() const noexcept { return experiment_active_.load(std::memory_order_acquire); }

    std::uint64_t ticks() const noexcept { return ticks_.load(std::memory_order_acquire); }
    bool zeroed() const noexcept { return zeroed_.load(std::memory_order_acquire); }
    bool finished() const noexcept { return finished_.load(std::memory_order_acquire); }
    bool running() const noexcept { return running_.load(std::memory_order_acquire); }

    // After join(): the whole run's figures.
    LoopSnapshot final_snapshot() const;
    // Readable from any thread at any time (atomic counters); percentiles cost O(bins).
    const LatencyHistogram& latency() const noexcept { return latency_; }
    const LatencyHistogram& compute() const noexcept { return compute_; }

private:
    void thread_main();
    bool wait_for_go();
    void ticking();                                                  // \note Real-time
    void one_tick(const TickTiming& tt, std::int64_t woke) noexcept;  // \note Real-time
    void last_tick() noexcept;                                       // \note Real-time
    bool claim(std::uint64_t id) noexcept;
    void apply(const LoopCommand& c, std::uint64_t tick) noexcept;  // \note Real-time
    void fill_snapshot(LoopSnapshot& s) const noexcept;             // \note Real-time: O(1)
    void ramp_road_home() noexcept;                                  // \note Real-time
    static void push_mark(void* self, std::uint64_t tick, const char* text) noexcept;

    Pipeline& pipe_;  // the tick, the DAQ, the controllers
    TickSink* sink_;
    Clock& clock_;
    RtLoopOptions opt_;
    LoopTimer timer_;
    LatencyHistogram latency_, compute_;
    std::uint64_t tick_no_ = 0;

    SpscQueue<LoopCommand> commands_{64};
    SpscQueue<LoopReply> replies_{64};
    SpscQueue<LoopSnapshot> snapshots_{16};
    SpscQueue<LoopMark> marks_{256};
    ExperimentSequencer experiment_;
    std::atomic<bool> experiment_active_{false};
    std::atomic<std::uint64_t> mark_drops_{0};

    std::thread thread_;
    RtReport report_;
    std::atomic<int> phase_{0};  // 0 created, 1 set up (report ready), 2 go
    std::atomic<bool> stop_{false}, running_{false}, zeroed_{false}, finished_{false};
    std::atomic<std::uint64_t> ticks_{0};
    std::atomic<std::uint64_t> claimed_{0};  // the highest command id taken or withdrawn
    std::int64_t next_snapshot_ = 0;
};

}  // namespace suspd::daemon
