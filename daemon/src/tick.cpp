#include "suspd/daemon/tick.hpp"

#include <cmath>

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

void Tick::fault(FaultCause c) noexcept {
    if (state_ != LoopState::Fault) fault_tick_ = rec_.tick;
    state_ = LoopState::Fault;
    last_fault_ = c;
    daq_.safe();
}

const TickRecord& Tick::run(std::uint64_t tick, std::int64_t t_ns, std::uint32_t overruns) noexcept {
    TickRecord& r = rec_;
    r.tick = tick;
    r.t_ns = t_ns;
    r.overruns = overruns;

    const drivers::Status st = daq_.read(raw_);
    r.daq_status = static_cast<std::uint8_t>(st);
    for (int i = 0; i < 2; ++i) r.counter[i] = raw_.counter[static_cast<std::size_t>(i)];
    for (int i = 0; i < 4; ++i) r.ai[i] = raw_.ai[static_cast<std::size_t>(i)];

    if (st == drivers::Status::Ok) {
        eng_ = units_.convert(raw_);
        if (!zeroed_) {
            units_.add_zero_sample(eng_);
            if (units_.zeroing_done()) {
                units_.commit_zero();
                zeroed_ = true;
                est_started_ = false;  // restart the estimator on zeroed values
            }
        }
    }
    r.x_chassis = eng_.x_chassis;
    r.x_wheel = eng_.x_wheel;
    r.x_road = eng_.x_road;
    r.acc = eng_.acc;

    control::Measurement m;
    m.x1 = eng_.x_chassis;
    m.x3 = eng_.x_wheel;
    m.zr = eng_.x_road;
    m.acc = eng_.acc;
    if (st == drivers::Status::Ok && zeroed_) {
        if (!est_started_) {
            est_.reset(m);
            est_started_ = true;
        }
        est_out_ = est_.update(m);
    }
    r.x1 = est_out_.x1;
    r.x2 = est_out_.x2;
    r.x3 = est_out_.x3;
    r.x4 = est_out_.x4;

    // Control: only when armed; IDLE and FAULT hold the safe voltage.
    control::ControlOutput out;
    bool controller_ok = true;
    const bool armed = state_ == LoopState::Armed;
    if (armed && selected_ != nullptr) {
        control::ControlInput in;
        in.x1 = est_out_.x1;
        in.x2 = est_out_.x2;
        in.u_applied = daq_.last_written();
        out = selected_->update(in);
        controller_ok = out.ok && est_out_.ok;
    }

    SupervisorInput sin;
    sin.daq = st;
    sin.raw = &raw_;
    sin.slots = &daq_.ai_slots();
    sin.eng = &eng_;
    sin.est = &est_out_;
    sin.armed = armed;
    sin.controller_ok = controller_ok;
    sin.saturated = out.saturated;
    sin.consecutive_overruns = overruns;
    // Faults are judged in every state; only an armed loop can make things worse, but
    // a fault seen in IDLE is latched too, so nobody arms into it unawares.
    const FaultCause cause = (st == drivers::Status::Ok && !zeroed_) ? FaultCause::None : sup_.check(sin);
    if (cause != FaultCause::None && state_ != LoopState::Fault) {
        state_ = LoopState::Fault;
        last_fault_ = cause;
        fault_tick_ = tick;
    }

    drivers::Status wst;
    if (state_ == LoopState::Armed) {
        wst = daq_.write(out.u_cmd);
    } else {
        wst = daq_.safe();
    }
    if (wst != drivers::Status::Ok && state_ != LoopState::Fault) {
        state_ = LoopState::Fault;
        last_fault_ = FaultCause::DaqError;
        fault_tick_ = tick;
        daq_.safe();
    }

    r.d1hat = out.d1hat;
    r.d2hat = out.d2hat;
    r.S = out.S;
    r.u_cmd = armed ? out.u_cmd : daq_.last_written();
    r.u_out = daq_.last_written();
    r.state = state_;
    r.controller = selected_ != nullptr ? static_cast<std::uint8_t>(selected_->kind()) : 0;
    r.fault = state_ == LoopState::Fault ? last_fault_ : FaultCause::None;
    return r;
}

}  // namespace suspd::daemon
