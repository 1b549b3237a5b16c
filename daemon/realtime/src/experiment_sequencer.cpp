#include "suspd/realtime/experiment_sequencer.hpp"

#include <algorithm>
#include <string_view>

#include "suspd/realtime/experiment_marks.hpp"

namespace suspd::daemon {

const char* to_string(ExperimentPhase p) noexcept {
    switch (p) {
        case ExperimentPhase::Idle: return "idle";
        case ExperimentPhase::Settle: return "settle";
        case ExperimentPhase::RampIn: return "ramp-in";
        case ExperimentPhase::Window: return "window";
        case ExperimentPhase::RampOut: return "ramp-out";
        case ExperimentPhase::Home: return "home";
        case ExperimentPhase::Between: return "between";
    }
    return "?";
}

const char* ExperimentSequencer::start(const ExperimentPlan* plan, Pipeline& pipe, std::uint64_t now) noexcept {
    if (plan_ != nullptr) return "an experiment is already running: stop it first";
    if (plan == nullptr || plan->segments.empty() || !plan->road) return "the experiment has no segments";
    if (pipe.road() == nullptr) return "no road servo: the channel map has none, or the DAQ cannot drive one";
    const Tick& t = pipe.tick();
    if (t.state() == LoopState::Fault) return "in FAULT: reset first";
    if (t.state() == LoopState::Armed) return "armed: disarm first (the experiment arms each controller itself)";
    if (!t.zeroed()) return "sensors are still being zeroed";
    if (!pipe.road()->at_rest()) return "the road plate is still on its way home";
    plan_ = plan;
    stop_ = false;
    stop_reason_ = "stopped";
    seg_ = 0;
    done_ticks_ = 0;
    armed_phase_ = false;
    prog_.active = true;
    prog_.segments = static_cast<int>(plan->segments.size());
    prog_.segment = 0;
    prog_.rep = 0;
    prog_.phase_fraction = 0.0;
    prog_.fraction = 0.0;
    prog_.start_tick = now;
    prog_.end_reason = "";
    prog_.end_fault = FaultCause::None;
    prog_.end_segment = 0;
    ++prog_.runs;
    enter(ExperimentPhase::Between);  // the first segment arms at the next tick
    MarkView m;
    m.kind = MarkKind::ExperimentStart;
    m.name = plan->name;
    m.of = prog_.segments;
    m.rep = plan->segments.back().rep;
    mark(now, m);
    update_progress();
    return nullptr;
}

void ExperimentSequencer::mark(std::uint64_t tick, const MarkView& m) noexcept {
    if (sink_ == nullptr) return;
    char text[120];
    format_mark(text, sizeof text, m);
    sink_(sink_ctx_, tick, text);
}

void ExperimentSequencer::enter(ExperimentPhase p) noexcept {
    prog_.phase = p;
    j_ = 0;
}

double ExperimentSequencer::target(std::uint64_t j) const noexcept {
    const ExperimentPlan& p = *plan_;
    const double rate = p.rate_hz;
    switch (prog_.phase) {
        case ExperimentPhase::RampIn: {
            // Profile time runs from -ramp to 0 here: the road arrives at the window moving
            // as the profile does, only its amplitude blended in.
            const double t = (static_cast<double>(j) - static_cast<double>(p.ramp_ticks)) / rate;
            return ramp_weight(j, p.ramp_ticks) * p.road->zr(t);
        }
        case ExperimentPhase::Window: return p.road->zr(static_cast<double>(j) / rate);
        case ExperimentPhase::RampOut: {
            const double t = static_cast<double>(p.window_ticks + j) / rate;
            return (1.0 - ramp_weight(j, p.ramp_ticks)) * p.road->zr(t);
        }
        default: return 0.0;
    }
}

void ExperimentSequencer::begin_segment(Pipeline& pipe, std::uint64_t tick) noexcept {
    const ExperimentSegment& s = plan_->segments[seg_];
    prog_.segment = static_cast<int>(seg_) + 1;  // also where a refused arm stops it
    pipe.select(s.controller);
    if (!pipe.tick().arm(nullptr)) {
        end(pipe, tick, "refused", pipe.tick().state() == LoopState::Fault ? pipe.tick().last_fault() : FaultCause::None);
        return;
    }
    armed_phase_ = true;
    prog_.rep = s.rep;
    prog_.controller = s.controller;
    MarkView m;
    m.kind = MarkKind::SegmentStart;
    m.n = prog_.segment;
    m.of = prog_.segments;
    m.rep = s.rep;
    m.controller = control::to_string(s.controller);
    m.road = plan_->road_label;
    mark(tick, m);
    enter(ExperimentPhase::Settle);
}

void ExperimentSequencer::end(Pipeline& pipe, std::uint64_t tick, const char* reason, FaultCause fault) noexcept {
    // The segment it stopped in (0 when it ran to its end, as the mark says).
    const int n = std::string_view(reason) == "done" ? 0 : prog_.segment;
    if (prog_.phase == ExperimentPhase::Window) {
        MarkView w;
        w.kind = MarkKind::WindowEnd;
        w.n = n;
        mark(tick, w);
    }
    // Disarmed here (unless in FAULT, which stays latched for the operator): the tick then
    // asks for rest, so the road ramps home while the valve goes safe.
    pipe.tick().disarm();
    MarkView m;
    m.kind = MarkKind::ExperimentEnd;
    m.reason = reason;
    if (fault != FaultCause::None) m.fault = to_string(fault);
    m.n = n;
    mark(tick, m);
    pipe.tick().set_road_target(0.0);
    plan_ = nullptr;
    armed_phase_ = false;
    prog_.active = false;
    prog_.end_reason = reason;
    prog_.end_fault = fault;
    prog_.end_segment = n;
    prog_.end_tick = tick;
    enter(ExperimentPhase::Idle);
}

void ExperimentSequencer::update_progress() noexcept {
    if (plan_ == nullptr) return;
    const ExperimentPlan& p = *plan_;
    std::uint64_t len = 1, before = 0;  // the phase's planned length, and the segment's ticks before it
    switch (prog_.phase) {
        case ExperimentPhase::Settle: len = p.settle_ticks; break;
        case ExperimentPhase::RampIn: len = p.ramp_ticks; before = p.settle_ticks; break;
        case ExperimentPhase::Window: len = p.window_ticks; before = p.settle_ticks + p.ramp_ticks; break;
        case ExperimentPhase::RampOut: len = p.ramp_ticks; before = p.settle_ticks + p.ramp_ticks + p.window_ticks; break;
        case ExperimentPhase::Home: len = p.home_cap_ticks; before = p.segment_ticks(); break;
        default: break;
    }
    prog_.phase_fraction = len > 0 ? std::min(1.0, static_cast<double>(j_) / static_cast<double>(len)) : 1.0;
    const std::uint64_t total = std::max<std::uint64_t>(1, p.total_ticks());
    prog_.fraction = std::min(1.0, static_cast<double>(done_ticks_ + before + std::min(j_, len)) / static_cast<double>(total));
}

void ExperimentSequencer::before_tick(Pipeline& pipe, std::uint64_t tick) noexcept {
    if (plan_ == nullptr) return;
    Tick& t = pipe.tick();
    if (t.state() == LoopState::Fault) return end(pipe, tick, "fault", t.last_fault());
    if (stop_) return end(pipe, tick, stop_reason_, FaultCause::None);
    if (armed_phase_ && t.state() != LoopState::Armed) return end(pipe, tick, "disarmed", FaultCause::None);

    const ExperimentPlan& p = *plan_;
    // Leave each phase whose ticks are spent (a zero-length phase is passed through at once).
    for (int guard = 0; guard < 8; ++guard) {
        bool next = false;
        switch (prog_.phase) {
            case ExperimentPhase::Between:
                if (seg_ >= p.segments.size()) return end(pipe, tick, "done", FaultCause::None);
                begin_segment(pipe, tick);
                if (plan_ == nullptr) return;  // the arm was refused
                next = true;
                break;
            case ExperimentPhase::Settle:
                if (j_ >= p.settle_ticks) {
                    enter(ExperimentPhase::RampIn);
                    next = true;
                }
                break;
            case ExperimentPhase::RampIn:
                if (j_ >= p.ramp_ticks) {
                    enter(ExperimentPhase::Window);
                    MarkView m;
                    m.kind = MarkKind::WindowStart;
                    m.n = prog_.segment;
                    mark(tick, m);
                    next = true;
                }
                break;
            case ExperimentPhase::Window:
                if (j_ >= p.window_ticks) {
                    enter(ExperimentPhase::RampOut);
                    MarkView m;
                    m.kind = MarkKind::WindowEnd;
                    m.n = prog_.segment;
                    mark(tick, m);
                    next = true;
                }
                break;
            case ExperimentPhase::RampOut:
                if (j_ >= p.ramp_ticks) {
                    enter(ExperimentPhase::Home);
                    next = true;
                }
                break;
            case ExperimentPhase::Home:
                if ((pipe.road() != nullptr && pipe.road()->at_rest()) || j_ >= p.home_cap_ticks) {
                    t.disarm();
                    armed_phase_ = false;
                    MarkView m;
                    m.kind = MarkKind::SegmentEnd;
                    m.n = prog_.segment;
                    mark(tick, m);
                    done_ticks_ += p.segment_ticks() + p.home_cap_ticks;
                    ++seg_;
                    enter(ExperimentPhase::Between);  // one tick disarmed between segments
                }
                break;
            case ExperimentPhase::Idle: return;
        }
        if (!next) break;
    }
    t.set_road_target(target(j_));
    ++j_;
    update_progress();
}

}  // namespace suspd::daemon
