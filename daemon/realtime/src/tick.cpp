#include "suspd/realtime/tick.hpp"

#include <limits>

namespace suspd::daemon {

Tick::Tick(drivers::Daq& daq, drivers::Units& units, control::StateEstimator& est, Supervisor& sup,
           bool zero)
    : daq_(daq), units_(units), est_(est), sup_(sup), zeroed_(!zero) {
    if (zero) units_.begin_zeroing();
}

bool Tick::arm(control::Controller* c) noexcept {
    if (c != nullptr) selected_ = c;
    if (state_ != LoopState::Idle || !zeroed_ || selected_ == nullptr || !est_started_) return false;
    control::ControlInput in;
    in.x1 = est_out_.x1;
    in.x2 = est_out_.x2;
    in.u_applied = daq_.last_written();
    selected_->reset(in);
    sup_.reset();
    state_ = LoopState::Armed;
    return true;
}

void Tick::disarm() noexcept {
    if (state_ == LoopState::Armed) state_ = LoopState::Idle;
}

bool Tick::reset_fault() noexcept {
    if (state_ != LoopState::Fault) return false;
    state_ = LoopState::Idle;
    sup_.reset();
    return true;
}

void Tick::latch(FaultCause cause) noexcept {
    if (state_ != LoopState::Fault) {
        state_ = LoopState::Fault;
        last_fault_ = cause;
        fault_tick_ = rec_.tick;
    }
}

void Tick::after_gap(std::uint32_t missed) noexcept {
    if (missed == 0 || !sup_.long_gap(missed)) return;
    // The estimator and the observer integrate one nominal period per tick: over a long gap
    // their state is stale. Armed, that is a FAULT (the controller stops here); otherwise
    // the estimator starts afresh on this tick's measurement.
    const FaultCause cause = sup_.check_gap(missed, state_ == LoopState::Armed);
    if (cause != FaultCause::None) latch(cause);
    est_started_ = false;
}

drivers::Status Tick::read_inputs() noexcept {
    const drivers::Status st = daq_.read(raw_);
    rec_.daq_status = static_cast<std::uint8_t>(st);
    for (std::size_t i = 0; i < 2; ++i) rec_.counter[i] = raw_.counter[i];
    for (std::size_t i = 0; i < 4; ++i) rec_.ai[i] = raw_.ai[i];
    if (st != drivers::Status::Ok) return st;  // eng_ keeps the last good values
    eng_ = units_.convert(raw_);
    if (!zeroed_) {
        units_.add_zero_sample(eng_);
        if (units_.zeroing_done()) {
            units_.commit_zero();
            zeroed_ = true;
            est_started_ = false;  // restart the estimator on zeroed values
        }
    }
    return st;
}

void Tick::estimate(drivers::Status st) noexcept {
    if (st != drivers::Status::Ok || !zeroed_) return;
    control::Measurement m;
    m.x1 = eng_.x_chassis;
    m.x3 = eng_.x_wheel;
    m.zr = eng_.x_road;
    m.acc = eng_.acc;
    if (!est_started_) {
        est_.reset(m);
        est_started_ = true;
    }
    est_out_ = est_.update(m);
}

control::ControlOutput Tick::control(bool& ok) noexcept {
    // Only an armed loop controls; IDLE and FAULT hold the safe voltage.
    control::ControlOutput out;
    ok = true;
    if (state_ != LoopState::Armed || selected_ == nullptr) return out;
    control::ControlInput in;
    in.x1 = est_out_.x1;
    in.x2 = est_out_.x2;
    in.u_applied = daq_.last_written();
    out = selected_->update(in);
    ok = out.ok && est_out_.ok;
    return out;
}

void Tick::supervise(drivers::Status st, const control::ControlOutput& out, bool ok) noexcept {
    // Faults are judged in every state: a fault seen in IDLE is latched too, so nobody
    // arms into it unawares. Readings taken while zeroing are not yet judged.
    if (st == drivers::Status::Ok && !zeroed_) return;
    SupervisorInput in;
    in.daq = st;
    in.raw = &raw_;
    in.slots = &daq_.ai_slots();
    in.eng = &eng_;
    in.est = &est_out_;
    in.armed = state_ == LoopState::Armed;
    in.controller_ok = ok;
    in.saturated = out.saturated;
    in.consecutive_overruns = rec_.overruns;
    in.road_servo = road_ != nullptr;
    in.road_cmd = daq_.last_road();
    in.road_velocity = road_ != nullptr ? road_->velocity() : 0.0;
    const FaultCause cause = sup_.check(in);
    if (cause != FaultCause::None) latch(cause);
}

void Tick::write(const control::ControlOutput& out) noexcept {
    const bool drive = state_ == LoopState::Armed;
    drivers::Status wst;
    if (road_ != nullptr) {
        // Both outputs in one write. Out of ARMED the road heads home and the valve goes
        // safe: a non-finite valve command is the safe voltage, not slew-limited (ValveStage).
        const double road = road_->step(drive ? road_target_ : 0.0);
        const double valve = drive ? out.u_cmd : std::numeric_limits<double>::quiet_NaN();
        wst = daq_.write_outputs(valve, road);
    } else {
        wst = drive ? daq_.write(out.u_cmd) : daq_.safe();
    }
    if (wst != drivers::Status::Ok) {
        latch(FaultCause::DaqError);
        daq_.safe();  // one more try: the valve must not keep the last command
        // The card kept the last road command it took: the next one starts from there.
        if (road_ != nullptr) road_->hold(daq_.last_road());
    }
}

const TickRecord& Tick::run(std::uint64_t tick, std::int64_t t_ns, std::uint32_t overruns,
                            std::uint32_t missed) noexcept {
    TickRecord& r = rec_;
    r.tick = tick;
    r.t_ns = t_ns;
    r.overruns = overruns;
    r.missed = missed;
    after_gap(missed);
    const bool was_armed = state_ == LoopState::Armed;

    const drivers::Status st = read_inputs();
    estimate(st);
    bool ok = true;
    const control::ControlOutput out = control(ok);
    supervise(st, out, ok);
    write(out);

    r.x_chassis = eng_.x_chassis;
    r.x_wheel = eng_.x_wheel;
    r.x_road = eng_.x_road;
    r.acc = eng_.acc;
    r.x1 = est_out_.x1;
    r.x2 = est_out_.x2;
    r.x3 = est_out_.x3;
    r.x4 = est_out_.x4;
    r.d1hat = out.d1hat;
    r.d2hat = out.d2hat;
    r.S = out.S;
    r.u_cmd = was_armed ? out.u_cmd : daq_.last_written();
    r.u_out = daq_.last_written();
    r.road_cmd = daq_.last_road();
    r.saturated = was_armed && out.saturated ? 1 : 0;
    r.state = state_;
    r.controller = selected_ != nullptr ? static_cast<std::uint8_t>(selected_->kind()) : 0;
    r.fault = state_ == LoopState::Fault ? last_fault_ : FaultCause::None;
    return r;
}

}  // namespace suspd::daemon
