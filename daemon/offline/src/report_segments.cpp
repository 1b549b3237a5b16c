// A segment's metrics from the measured signals, and the armed segments of a recording
// without experiment marks.
#include <cmath>
#include <limits>
#include <utility>

#include "suspd/offline/report_detail.hpp"
#include "suspd/realtime/tick_metrics.hpp"

namespace suspd::daemon::report_detail {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::optional<double> finite_or_none(double v) {
    return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

}  // namespace

SegmentAccumulator::SegmentAccumulator(const Setup& s, const ReportOptions& opt, Segment head)
    : s_(s), seg_(std::move(head)), metrics_(s.rate_hz, s.xR, s.weighting) {
    if (opt.traces) trace_.emplace(opt.trace_buckets);
}

void SegmentAccumulator::add(const TickRecord& r, double t) {
    if (seg_.ticks == 0) {
        seg_.t0 = t;
        seg_.first_tick = r.tick;
        seg_.controller_id = r.controller;
        if (seg_.controller.empty()) seg_.controller = controller_name(r.controller);
    }
    seg_.t1 = t;
    seg_.last_tick = r.tick;
    ++seg_.ticks;
    seg_.missed_slots += r.missed;

    const MeasuredChannels& ch = s_.channels;
    // What a channel the recording did not measure would give is not a measurement: zero.
    control::MetricsSample m = tick_metrics_sample(r, s_.tyre.kt, s_.load);
    if (!ch.accel) m.acc = 0.0;
    if (!ch.chassis) m.x1 = 0.0;
    if (!(ch.chassis && ch.wheel)) m.deflection = 0.0;
    if (!(ch.wheel && ch.road)) {
        m.tire_force = 0.0;
        m.liftoff = false;
    }
    const double ft = m.tire_force;
    metrics_.add(m);
    if (trace_) {
        trace_->add(t - seg_.t0, {ch.accel ? r.acc : kNaN, ch.chassis ? r.x_chassis : kNaN,
                                  ch.chassis && ch.wheel ? m.deflection / s_.xR : kNaN,
                                  ch.wheel && ch.road ? ft / s_.load : kNaN, ch.road ? r.x_road : kNaN, r.u_out});
    }
}

Segment SegmentAccumulator::close(std::string ended_by, std::string fault) {
    Segment g = std::move(seg_);
    g.ended_by = std::move(ended_by);
    g.fault = std::move(fault);
    g.rejected = metrics_.rejected();
    const MeasuredChannels& ch = s_.channels;
    if (metrics_.samples() > 0) {
        const control::Metrics m = metrics_.result();
        if (ch.accel) {
            g.rms_acc = finite_or_none(m.rms_acc);
            g.rms_acc_w = finite_or_none(m.rms_acc_w);
            g.crest_factor = finite_or_none(m.crest_factor);
            g.mtvv = finite_or_none(m.mtvv);
            g.vdv = finite_or_none(m.vdv);
            g.peak_acc = finite_or_none(m.peak_acc);
        }
        if (ch.chassis) g.peak_x1 = finite_or_none(m.peak_x1);
        if (ch.chassis && ch.wheel) g.peak_rsd = finite_or_none(m.peak_rsd);
        if (ch.wheel && ch.road) {
            g.peak_rtf = finite_or_none(m.peak_rtf);
            g.liftoff_frac = finite_or_none(m.liftoff_frac);
        }
        g.sat_frac = std::isfinite(m.sat_frac) ? m.sat_frac : 0.0;
    }
    if (trace_) g.trace = trace_->points();
    return g;
}

void ArmedSegmenter::tick(const TickRecord& r, double t, bool consecutive) {
    if (open_) {
        const char* why = nullptr;
        if (!consecutive) why = "tick gap";
        else if (r.state == LoopState::Fault) why = "fault";
        else if (r.state != LoopState::Armed) why = "disarm";
        else if (r.controller != open_->segment().controller_id) why = "controller change";
        if (why != nullptr) {
            segments_.push_back(open_->close(why, r.state == LoopState::Fault ? fault_name(r.fault) : std::string()));
            open_.reset();
        }
    }
    if (r.state != LoopState::Armed) return;
    if (!open_) open_.emplace(s_, opt_, Segment{});
    open_->add(r, t);
}

std::vector<Segment> ArmedSegmenter::finish() {
    if (open_) segments_.push_back(open_->close("end", {}));
    open_.reset();
    return std::move(segments_);
}

}  // namespace suspd::daemon::report_detail
