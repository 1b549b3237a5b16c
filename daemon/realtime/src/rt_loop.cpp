#include "suspd/realtime/rt_loop.hpp"

#include <cmath>
#include <cstring>

#include "suspd/realtime/gain_step.hpp"

namespace suspd::daemon {

namespace {
constexpr std::int64_t kSnapshotEveryNs = 100'000'000;  // 10 status updates a second

void set_error(LoopReply& r, const char* msg) noexcept {
    std::strncpy(r.error, msg, sizeof r.error - 1);
    r.error[sizeof r.error - 1] = '\0';
}
}  // namespace

RtLoop::RtLoop(Pipeline& pipe, TickSink* sink, Clock& clock, const RtLoopOptions& opt)
    : pipe_(pipe),
      sink_(sink),
      clock_(clock),
      opt_(opt),
      timer_(clock, static_cast<std::int64_t>(1e9 / opt.rate_hz + 0.5)) {
    experiment_.set_mark_sink(&RtLoop::push_mark, this);
}

void RtLoop::push_mark(void* self, std::uint64_t tick, const char* text) noexcept {
    auto* loop = static_cast<RtLoop*>(self);
    LoopMark m;
    m.tick = tick;
    std::strncpy(m.text, text, sizeof m.text - 1);
    if (!loop->marks_.try_push(m)) loop->mark_drops_.fetch_add(1, std::memory_order_relaxed);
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
    if (!wait_for_go()) {
        pipe_.daq().safe();
        return;
    }
    running_.store(true, std::memory_order_release);
    ticking();
    last_tick();
    pipe_.daq().safe();
    running_.store(false, std::memory_order_release);
}

bool RtLoop::wait_for_go() {
    while (phase_.load(std::memory_order_acquire) < 2) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return !stop_.load(std::memory_order_acquire);
}

void RtLoop::ticking() {
    timer_.start();
    // A timed run ends on time, stalls included: its last tick is the one of slot N - 1.
    const auto n = static_cast<std::uint64_t>(std::llround(opt_.duration_s * opt_.rate_hz));
    const std::uint64_t last_slot = n > 0 ? n - 1 : 0;
    while (!stop_.load(std::memory_order_acquire)) {
        // The last tick of a timed run is the disarmed one of last_tick(): it writes safe.
        if (n > 0 && timer_.next_slot() >= last_slot) {
            finished_.store(true, std::memory_order_release);
            break;
        }
        const TickTiming tt = timer_.wait_next();
        one_tick(tt, clock_.now_ns());
    }
}

void RtLoop::one_tick(const TickTiming& tt, std::int64_t woke) noexcept {
    // Commands take effect here, at a tick boundary, and are recorded with this tick.
    LoopCommand cmd;
    while (commands_.try_pop(cmd))
        if (claim(cmd.id)) apply(cmd, tick_no_);
    experiment_.before_tick(pipe_, tick_no_);

    TickRecord rec = pipe_.tick().run(tick_no_, tt.deadline_ns, timer_.consecutive_overruns(), tt.missed);
    experiment_active_.store(experiment_.active(), std::memory_order_release);
    if (!zeroed_.load(std::memory_order_relaxed) && pipe_.tick().zeroed()) {
        zeroed_.store(true, std::memory_order_release);
        if (opt_.arm_when_ready) pipe_.tick().arm(nullptr);
    }
    ++tick_no_;
    ticks_.store(tick_no_, std::memory_order_release);
    // The snapshot is O(1) (no percentiles here) and counted in this tick's compute time.
    if (woke >= next_snapshot_) {
        LoopSnapshot s;
        fill_snapshot(s);
        snapshots_.try_push(s);  // a full queue only means nobody is reading status
        next_snapshot_ = woke + kSnapshotEveryNs;
    }
    const std::int64_t done = clock_.now_ns();
    rec.latency_us = static_cast<float>(static_cast<double>(tt.latency_ns) * 1e-3);
    rec.compute_us = static_cast<float>(static_cast<double>(done - woke) * 1e-3);
    latency_.add(static_cast<double>(tt.latency_ns) * 1e-3);
    compute_.add(static_cast<double>(done - woke) * 1e-3);
    if (sink_ != nullptr) sink_->push(rec);
}

void RtLoop::ramp_road_home() noexcept {
    // A road plate away from rest is brought home before the loop lets go of it: disarmed
    // ticks (valve safe) while the shaper ramps it in, at most its worst-case time.
    const RoadShaper* road = pipe_.road();
    if (road == nullptr) return;
    for (long n = road->home_ticks(); n > 0 && !road->at_rest(); --n) {
        const TickTiming tt = timer_.wait_next();
        pipe_.tick().disarm();
        TickRecord rec = pipe_.tick().run(tick_no_, tt.deadline_ns, 0, tt.missed);
        if (sink_ != nullptr) sink_->push(rec);
        ++tick_no_;
        ticks_.store(tick_no_, std::memory_order_release);
    }
}

void RtLoop::last_tick() noexcept {
    // Every way out of the loop leaves the valve at its safe voltage and the road at rest.
    // A running experiment ends ("stopped"), the road ramps home, then one last tick,
    // disarmed, writes the safe voltage through the normal path, so the recording ends on it.
    if (experiment_.active()) {
        experiment_.request_stop();
        experiment_.before_tick(pipe_, tick_no_);
        experiment_active_.store(false, std::memory_order_release);
    }
    ramp_road_home();
    const TickTiming tt = timer_.wait_next();
    pipe_.tick().disarm();
    TickRecord rec = pipe_.tick().run(tick_no_, tt.deadline_ns, 0, tt.missed);
    if (sink_ != nullptr) sink_->push(rec);
    ++tick_no_;
    ticks_.store(tick_no_, std::memory_order_release);
}

bool RtLoop::claim(std::uint64_t id) noexcept {
    std::uint64_t prev = claimed_.load(std::memory_order_acquire);
    while (prev < id)
        if (claimed_.compare_exchange_weak(prev, id, std::memory_order_acq_rel)) return true;
    return false;
}

void RtLoop::apply(const LoopCommand& c, std::uint64_t tick) noexcept {
    LoopReply r;
    r.id = c.id;
    r.tick = tick;
    if (experiment_.active() && (c.kind == LoopCommand::Kind::Arm || c.kind == LoopCommand::Kind::SelectController)) {
        // The experiment arms and selects each segment's controller itself.
        set_error(r, "an experiment is running: stop it first (experiment stop)");
        replies_.try_push(r);
        return;
    }
    switch (c.kind) {
        case LoopCommand::Kind::Arm:
            r.ok = pipe_.tick().arm(nullptr);
            if (!r.ok)
                set_error(r, pipe_.tick().state() == LoopState::Fault ? "in FAULT: reset first"
                             : pipe_.tick().state() == LoopState::Armed ? "already armed"
                             : !pipe_.tick().zeroed()                  ? "sensors are still being zeroed"
                                                                : "cannot arm now");
            break;
        case LoopCommand::Kind::Disarm:
            if (experiment_.active()) {
                // Between two segments the loop is not armed, but the experiment would arm
                // the next one: a disarm ends the experiment, whenever it comes.
                experiment_.request_stop("disarmed");
                pipe_.tick().disarm();
                r.ok = true;
                break;
            }
            r.ok = pipe_.tick().state() == LoopState::Armed;
            pipe_.tick().disarm();
            if (!r.ok) set_error(r, "not armed");
            break;
        case LoopCommand::Kind::Reset:
            if (experiment_.active()) {
                // The experiment ends on the FAULT at this tick's start (and records why); a
                // reset before that would hide the cause.
                set_error(r, "the experiment is ending on its FAULT: reset again in a moment");
                break;
            }
            r.ok = pipe_.tick().reset_fault();
            if (!r.ok) set_error(r, "not in FAULT");
            break;
        case LoopCommand::Kind::SelectController:
            if (pipe_.tick().state() != LoopState::Idle) {
                set_error(r, "the controller can be changed in IDLE only: disarm first");
                break;
            }
            pipe_.select(c.controller);
            r.ok = true;
            break;
        case LoopCommand::Kind::StartExperiment:
            if (const char* why = experiment_.start(c.plan, pipe_, tick)) {
                set_error(r, why);
                break;
            }
            experiment_active_.store(true, std::memory_order_release);
            r.ok = true;
            break;
        case LoopCommand::Kind::StopExperiment:
            r.ok = experiment_.active();
            experiment_.request_stop();
            if (!r.ok) set_error(r, "no experiment is running");
            break;
        case LoopCommand::Kind::SetGains:
            // Validated off the loop; while armed, only a moderate step (armed_gain_step).
            if (const char* why = pipe_.tick().state() == LoopState::Armed ? armed_gain_step(pipe_.gains(), c.gains)
                                                                    : nullptr) {
                set_error(r, why);
                break;
            }
            pipe_.set_gains(c.gains);
            r.ok = true;
            break;
    }
    replies_.try_push(r);
}

void RtLoop::fill_snapshot(LoopSnapshot& s) const noexcept {
    s.tick = tick_no_;
    s.state = pipe_.tick().state();
    s.controller = pipe_.selected();
    s.fault = pipe_.tick().last_fault();
    s.fault_tick = pipe_.tick().fault_tick();
    s.zeroed = pipe_.tick().zeroed();
    s.overruns = timer_.overrun_ticks();
    s.missed = timer_.missed_slots();
    s.drops = sink_ != nullptr ? sink_->drops() : 0;
    s.u_out = pipe_.daq().last_written();
    s.road_cmd = pipe_.daq().last_road();
    s.road_servo = pipe_.road() != nullptr;
    s.experiment = experiment_.progress();
}

LoopSnapshot RtLoop::final_snapshot() const {
    LoopSnapshot s;
    fill_snapshot(s);
    return s;
}

}  // namespace suspd::daemon
