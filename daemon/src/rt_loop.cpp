#include "suspd/daemon/rt_loop.hpp"

#include <cstring>

namespace suspd::daemon {

namespace {
constexpr std::int64_t kSnapshotEveryNs = 100'000'000;  // 10 status updates a second

void set_error(LoopReply& r, const char* msg) noexcept {
    std::strncpy(r.error, msg, sizeof r.error - 1);
    r.error[sizeof r.error - 1] = '\0';
}
}  // namespace

RtLoop::RtLoop(Tick& tick, drivers::Daq& daq, std::array<control::Controller*, 3> controllers, Recorder* recorder,
               Clock& clock, const RtLoopOptions& opt)
    : tick_(tick),
      daq_(daq),
      ctrls_(controllers),
      recorder_(recorder),
      clock_(clock),
      opt_(opt),
      timer_(clock, static_cast<std::int64_t>(1e9 / opt.rate_hz + 0.5)),
      selected_(opt.initial) {
    gains_ = ctrls_[static_cast<std::size_t>(selected_)]->gains();
    tick_.set_controller(ctrls_[static_cast<std::size_t>(selected_)]);
}

RtLoop::~RtLoop() {
    request_stop();
    if (thread_.joinable()) {
        phase_.store(2, std::memory_order_release);
        thread_.join();
    }
}

RtReport RtLoop::start() {
    thread_ = std::thread([this] { thread_main(); });
    while (phase_.load(std::memory_order_acquire) < 1) std::this_thread::yield();
    return report_;
}

void RtLoop::go() { phase_.store(2, std::memory_order_release); }

void RtLoop::request_stop() noexcept { stop_.store(true, std::memory_order_release); }

void RtLoop::join() {
    go();  // a loop stopped before go() must still leave its wait
    if (thread_.joinable()) thread_.join();
}

void RtLoop::thread_main() {
    // Thread-level real-time set-up (memory locking is process-wide and done by the caller).
    RtOptions ro;
    ro.lock_memory = false;
    ro.heap_reserve_kib = 0;
    ro.stack_prefault_kib = opt_.stack_prefault_kib;
    ro.fifo_priority = opt_.fifo_priority;
    ro.cpus = opt_.cpus;
    ro.check_preempt_rt = false;
    report_ = apply_rt_setup(ro);
    phase_.store(1, std::memory_order_release);
    while (phase_.load(std::memory_order_acquire) < 2) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (stop_.load(std::memory_order_acquire)) {
        daq_.safe();
        return;
    }

    running_.store(true, std::memory_order_release);
    timer_.start();
    std::int64_t next_snapshot = 0;
    bool announced_zero = false;
    while (!stop_.load(std::memory_order_acquire)) {
        // The last tick of a timed run is the disarmed one below: it writes the safe voltage.
        if (opt_.duration_ticks != 0 && tick_no_ + 1 >= opt_.duration_ticks) break;
        const TickTiming tt = timer_.wait_next();
        const std::int64_t woke = clock_.now_ns();

        // Commands take effect here, at a tick boundary, and are recorded with this tick.
        LoopCommand cmd;
        while (commands_.try_pop(cmd)) apply(cmd, tick_no_);

        TickRecord rec = tick_.run(tick_no_, tt.deadline_ns, timer_.consecutive_overruns());
        if (!announced_zero && tick_.zeroed()) {
            announced_zero = true;
            zeroed_.store(true, std::memory_order_release);
            if (opt_.arm_when_ready) tick_.arm(nullptr);
        }
        const std::int64_t done = clock_.now_ns();
        rec.latency_us = static_cast<float>(static_cast<double>(tt.latency_ns) * 1e-3);
        rec.compute_us = static_cast<float>(static_cast<double>(done - woke) * 1e-3);
        latency_.add(static_cast<double>(tt.latency_ns) * 1e-3);
        compute_.add(static_cast<double>(done - woke) * 1e-3);
        if (recorder_ != nullptr) recorder_->push(rec);

        ++tick_no_;
        ticks_.store(tick_no_, std::memory_order_release);
        if (done >= next_snapshot) {
            LoopSnapshot s;
            fill_snapshot(s);
            snapshots_.try_push(s);  // a full queue only means nobody is reading status
            next_snapshot = done + kSnapshotEveryNs;
        }
    }
    // Every way out of the loop leaves the valve at its safe voltage. One last tick,
    // disarmed, writes it through the normal path, so the recording ends on it.
    {
        const TickTiming tt = timer_.wait_next();
        tick_.disarm();
        TickRecord rec = tick_.run(tick_no_, tt.deadline_ns, 0);
        if (recorder_ != nullptr) recorder_->push(rec);
        ++tick_no_;
        ticks_.store(tick_no_, std::memory_order_release);
    }
    daq_.safe();
    if (opt_.duration_ticks != 0 && tick_no_ >= opt_.duration_ticks) finished_.store(true, std::memory_order_release);
    running_.store(false, std::memory_order_release);
}

void RtLoop::apply(const LoopCommand& c, std::uint64_t tick) noexcept {
    LoopReply r;
    r.id = c.id;
    r.tick = tick;
    switch (c.kind) {
        case LoopCommand::Kind::Arm:
            r.ok = tick_.arm(nullptr);
            if (!r.ok)
                set_error(r, tick_.state() == LoopState::Fault ? "in FAULT: reset first"
                             : tick_.state() == LoopState::Armed ? "already armed"
                             : !tick_.zeroed()                  ? "sensors are still being zeroed"
                                                                : "cannot arm now");
            break;
        case LoopCommand::Kind::Disarm:
            r.ok = tick_.state() == LoopState::Armed;
            tick_.disarm();
            if (!r.ok) set_error(r, "not armed");
            break;
        case LoopCommand::Kind::Reset:
            r.ok = tick_.reset_fault();
            if (!r.ok) set_error(r, "not in FAULT");
            break;
        case LoopCommand::Kind::SelectController:
            if (tick_.state() != LoopState::Idle) {
                set_error(r, "the controller can be changed in IDLE only: disarm first");
                break;
            }
            selected_ = c.controller;
            tick_.set_controller(ctrls_[static_cast<std::size_t>(selected_)]);
            r.ok = true;
            break;
        case LoopCommand::Kind::SetGains:
            // Validated off the loop; every controller takes the same gain set.
            for (auto* k : ctrls_) k->set_gains(c.gains);
            gains_ = c.gains;
            r.ok = true;
            break;
    }
    replies_.try_push(r);
}

void RtLoop::fill_snapshot(LoopSnapshot& s) const noexcept {
    s.tick = tick_no_;
    s.state = tick_.state();
    s.controller = selected_;
    s.fault = tick_.last_fault();
    s.fault_tick = tick_.fault_tick();
    s.zeroed = tick_.zeroed();
    s.gains = gains_;
    s.latency = latency_.figures();
    s.compute = compute_.figures();
    s.overruns = timer_.overrun_ticks();
    s.missed = timer_.missed_slots();
    s.drops = recorder_ != nullptr ? recorder_->drops() : 0;
    s.u_out = daq_.last_written();
}

LoopSnapshot RtLoop::final_snapshot() const {
    LoopSnapshot s;
    fill_snapshot(s);
    return s;
}

}  // namespace suspd::daemon
