// An experiment's measured windows (from its marks) and its summary per controller.
#include <algorithm>
#include <cmath>
#include <utility>

#include "suspd/offline/report_detail.hpp"

namespace suspd::daemon::report_detail {

namespace {

// A damaged or odd recording could repeat the same complaint at every mark.
constexpr std::size_t kMaxWarnings = 20;

ControllerSummary& controller_entry(ExperimentSummary& s, const std::string& controller) {
    for (ControllerSummary& c : s.controllers)
        if (c.controller == controller) return c;
    s.controllers.push_back({});
    s.controllers.back().controller = controller;
    return s.controllers.back();
}

}  // namespace

void ExperimentSegmenter::warn(std::string w) {
    if (warned_ < kMaxWarnings) warnings_.push_back(std::move(w));
    else if (warned_ == kMaxWarnings) warnings_.push_back("more experiment marks out of place: not listed");
    ++warned_;
}

ExperimentEnd ExperimentSegmenter::end_at(std::string reason, std::string fault, int n, std::optional<double> t) const {
    ExperimentEnd e{std::move(reason), std::move(fault), n, {}, 0, t};
    if (const auto it = info_.find(n); it != info_.end()) {
        e.controller = it->second.controller;
        e.rep = it->second.rep;
    }
    return e;
}

void ExperimentSegmenter::close(bool completed, std::string ended_by, std::string fault) {
    if (!open_) return;
    Segment g = open_->close(std::move(ended_by), std::move(fault));
    open_.reset();
    if (g.window) g.window->completed = completed;
    segments_.push_back(std::move(g));
}

void ExperimentSegmenter::mark(const Mark& m, std::uint64_t tick, std::optional<double> t) {
    const std::string at = " (tick " + std::to_string(tick) + ")";
    switch (m.kind) {
        case MarkKind::ExperimentStart:
            if (started_ && !second_) {
                if (!ended_) summary_.end = end_at("unfinished", {}, open_ ? open_->segment().window->n : cut_n_, t);
                warn("the recording holds more than one experiment: the summary is of the first, every window is "
                     "a segment" + at);
                second_ = true;
            }
            if (open_ || pending_) {
                warn("experiment " + m.name + " starts inside window " +
                     std::to_string(open_ ? open_->segment().window->n : pending_->window->n) + at);
                close(false, "next experiment", {});
                pending_.reset();
            }
            if (second_) {
                if (!summarised_) summarised_ = segments_.size();
            } else {
                summary_.name = m.name;
                summary_.segments = m.of;
                summary_.repetitions = m.rep;
            }
            info_.clear();
            cut_n_ = 0;
            started_ = true;
            ended_ = false;
            break;
        case MarkKind::SegmentStart:
            info_[m.n] = {m.of, m.rep, m.controller, m.road};
            if (!second_) {
                if (summary_.road.empty()) summary_.road = m.road;
                if (!m.controller.empty()) (void)controller_entry(summary_, m.controller);
            }
            break;
        case MarkKind::WindowStart: {
            if (open_ || pending_) {
                warn("window " + std::to_string(m.n) + " starts inside window " +
                     std::to_string(open_ ? open_->segment().window->n : pending_->window->n) + at);
                close(false, "next window", {});
                pending_.reset();
            }
            Segment head;
            head.window.emplace();
            head.window->n = m.n;
            const auto it = info_.find(m.n);
            if (it != info_.end()) {
                head.controller = it->second.controller;  // empty: the ticks' controller
                head.window->of = it->second.of;
                head.window->rep = it->second.rep;
                head.window->road = it->second.road;
            } else {
                warn("window " + std::to_string(m.n) + " has no `segment start`: its controller is the ticks'" + at);
            }
            pending_ = std::move(head);
            cut_n_ = 0;
            break;
        }
        case MarkKind::WindowEnd:
            if (open_ && open_->segment().window->n == m.n) {
                close(true, "window end", {});
            } else if (pending_ && pending_->window->n == m.n) {
                warn("window " + std::to_string(m.n) + " holds no tick" + at);
                pending_.reset();
            } else if (cut_n_ != m.n) {
                warn("`window end n=" + std::to_string(m.n) + "` without its window" + at);
            }
            break;
        case MarkKind::SegmentEnd:
            if (open_ && open_->segment().window->n == m.n) close(false, "segment end", {});
            if (pending_ && pending_->window->n == m.n) pending_.reset();
            break;
        case MarkKind::ExperimentEnd: {
            const int n = m.n > 0 ? m.n : open_ ? open_->segment().window->n : cut_n_;
            if (m.reason == "fault") close(false, "fault", m.fault);
            else close(false, "experiment " + (m.reason.empty() ? std::string("end") : m.reason), {});
            pending_.reset();
            if (!second_) {
                if (!started_) warn("the recording begins after its experiment's start (no `experiment start`)");
                summary_.end = end_at(m.reason.empty() ? std::string("?") : m.reason, m.fault, n, t);
            }
            started_ = true;
            ended_ = true;
            break;
        }
    }
}

void ExperimentSegmenter::tick(const TickRecord& r, double t) {
    if (pending_) {
        open_.emplace(s_, opt_, std::move(*pending_));
        pending_.reset();
    }
    if (!open_) return;
    // Only what was measured ARMED under the window's controller counts: a FAULT or a
    // disarm inside the window cuts it short there.
    if (r.state != LoopState::Armed) {
        const int n = open_->segment().window->n;
        if (open_->ticks() == 0) warn("window " + std::to_string(n) + " starts with the loop " + to_string(r.state) +
                                      ": nothing measured (tick " + std::to_string(r.tick) + ")");
        if (r.state == LoopState::Fault) close(false, "fault", fault_name(r.fault));
        else close(false, "disarm", {});
        cut_n_ = n;
        if (!segments_.empty() && segments_.back().ticks == 0) segments_.pop_back();
        return;
    }
    open_->add(r, t);
}

std::vector<Segment> ExperimentSegmenter::finish(ExperimentSummary& summary, std::size_t& summarised) {
    if (pending_) warn("window " + std::to_string(pending_->window->n) + " holds no tick: the recording ends");
    pending_.reset();
    const int n = open_ ? open_->segment().window->n : cut_n_;
    close(false, "end", {});
    if (!ended_ && !second_) summary_.end = end_at("unfinished", {}, n, std::nullopt);
    if (!started_) warn("the recording begins after its experiment's start (no `experiment start`)");
    summary = std::move(summary_);
    summarised = summarised_.value_or(segments_.size());
    return std::move(segments_);
}

std::optional<double> change_pct(const std::optional<double>& x, const std::optional<double>& p) {
    if (!x || !p || *p == 0.0) return std::nullopt;
    const double c = (*x - *p) / *p * 100.0;
    return std::isfinite(c) ? std::optional<double>(c) : std::nullopt;
}

void summarise(ExperimentSummary& summary, const std::vector<Segment>& windows, std::size_t n) {
    n = std::min(n, windows.size());
    for (std::size_t i = 0; i < n; ++i) {
        const Segment& g = windows[i];
        ControllerSummary& c = controller_entry(summary, g.controller);
        if (g.window && g.window->completed) ++c.repetitions;
        else ++c.cut_short;
    }
    for (ControllerSummary& c : summary.controllers) {
        for (const ExperimentMetric& m : kExperimentMetrics) {
            MetricSummary& out = c.*m.summary;
            double sum = 0.0, lo = 0.0, hi = 0.0;
            int count = 0;
            for (std::size_t i = 0; i < n; ++i) {
                const Segment& g = windows[i];
                const std::optional<double>& v = g.*m.segment;
                if (g.controller != c.controller || !g.window || !g.window->completed || !v) continue;
                lo = count == 0 ? *v : std::min(lo, *v);
                hi = count == 0 ? *v : std::max(hi, *v);
                sum += *v;
                ++count;
            }
            if (count == 0) continue;
            out.mean = sum / count;
            if (count > 1) {
                out.min = lo;
                out.max = hi;
            }
        }
    }
    const ControllerSummary* passive = nullptr;
    for (const ControllerSummary& c : summary.controllers)
        if (c.controller == "passive" && c.repetitions > 0) passive = &c;
    if (passive == nullptr) return;
    for (ControllerSummary& c : summary.controllers)
        for (const ExperimentMetric& m : kExperimentMetrics)
            (c.*m.summary).change_vs_passive_pct = change_pct((c.*m.summary).mean, (passive->*m.summary).mean);
}

}  // namespace suspd::daemon::report_detail
