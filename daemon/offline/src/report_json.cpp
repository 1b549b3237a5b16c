// `suspd report --json`: the segments, and an experiment's summary, as one JSON object.
#include <cmath>

#include "suspd/offline/report_detail.hpp"
#include "suspd/offline/report_paper.hpp"

namespace suspd::daemon {

using report_detail::kExperimentMetrics;
using report_detail::kMetricRows;
using report_detail::MetricRow;

namespace {

nlohmann::ordered_json opt_json(const std::optional<double>& v) {
    return v && std::isfinite(*v) ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json finite_json(double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json text_or_null(const std::string& s) {
    return s.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(s);
}

nlohmann::ordered_json window_json(const std::optional<ExperimentWindow>& w) {
    if (!w) return nullptr;
    nlohmann::ordered_json j;
    j["n"] = w->n;
    j["of"] = w->of;
    j["rep"] = w->rep;
    j["road"] = text_or_null(w->road);
    j["completed"] = w->completed;
    return j;
}

nlohmann::ordered_json paper_json(const PaperTable& t) {
    nlohmann::ordered_json j;
    j["table"] = t.name;
    j["road"] = t.road;
    j["note"] = kPaperUnitsNote;
    nlohmann::ordered_json cs = nlohmann::ordered_json::array();
    for (const char* c : t.controllers) {
        nlohmann::ordered_json o, pct;
        o["controller"] = c;
        for (const auto& m : kExperimentMetrics) {
            const double* v = paper_value(t, m.key, c);
            const double* p = paper_value(t, m.key, "passive");
            o[m.key] = v != nullptr ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
            pct[m.key] = v != nullptr && p != nullptr
                             ? opt_json(report_detail::change_pct(*v, *p))
                             : nlohmann::ordered_json(nullptr);
        }
        o["change_vs_passive_pct"] = std::move(pct);
        cs.push_back(std::move(o));
    }
    j["controllers"] = std::move(cs);
    return j;
}

nlohmann::ordered_json experiment_json(const ExperimentSummary& e) {
    nlohmann::ordered_json j;
    j["name"] = text_or_null(e.name);
    j["road"] = text_or_null(e.road);
    auto positive = [](int v) { return v > 0 ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); };
    nlohmann::ordered_json end;
    end["reason"] = e.end.reason;
    end["fault"] = text_or_null(e.end.fault);
    end["segment"] = positive(e.end.segment);
    end["t"] = opt_json(e.end.t);
    end["controller"] = text_or_null(e.end.controller);
    end["rep"] = positive(e.end.rep);
    j["end"] = std::move(end);
    nlohmann::ordered_json cs = nlohmann::ordered_json::array();
    for (const ControllerSummary& c : e.controllers) {
        nlohmann::ordered_json o, pct, spread;
        o["controller"] = c.controller;
        o["repetitions"] = c.repetitions;
        bool any_spread = false;
        for (const auto& m : kExperimentMetrics) {
            const MetricSummary& s = c.*m.summary;
            o[m.key] = opt_json(s.mean);
            pct[m.key] = opt_json(s.change_vs_passive_pct);
            spread[m.key] = s.min && s.max ? nlohmann::ordered_json{{"min", opt_json(s.min)}, {"max", opt_json(s.max)}}
                                           : nlohmann::ordered_json(nullptr);
            any_spread = any_spread || (s.min && s.max);
        }
        o["change_vs_passive_pct"] = std::move(pct);
        o["cut_short"] = c.cut_short;
        o["spread"] = any_spread ? std::move(spread) : nlohmann::ordered_json(nullptr);
        cs.push_back(std::move(o));
    }
    j["controllers"] = std::move(cs);
    j["segments"] = e.segments;
    j["repetitions"] = e.repetitions;
    const PaperTable* t = paper_table(e);
    j["paper"] = t != nullptr ? paper_json(*t) : nlohmann::ordered_json(nullptr);
    return j;
}

}  // namespace

nlohmann::ordered_json report_json(const std::vector<RecordingReport>& rs) {
    nlohmann::ordered_json all = nlohmann::ordered_json::array();
    for (const RecordingReport& r : rs) {
        nlohmann::ordered_json j;
        j["path"] = r.path;
        j["weighting"] = r.recording ? nlohmann::ordered_json(control::to_string(r.weighting)) : nullptr;
        nlohmann::ordered_json segs = nlohmann::ordered_json::array();
        for (const Segment& g : r.segments) {
            nlohmann::ordered_json s;
            s["controller"] = g.controller;
            s["t0"] = finite_json(g.t0);
            s["t1"] = finite_json(g.t1);
            for (const MetricRow& m : kMetricRows) s[m.key] = opt_json(g.*m.field);
            s["sat_frac"] = finite_json(g.sat_frac);
            s["liftoff_frac"] = opt_json(g.liftoff_frac);
            s["ticks"] = g.ticks;
            s["first_tick"] = g.first_tick;
            s["last_tick"] = g.last_tick;
            s["missed_slots"] = g.missed_slots;
            s["rejected"] = g.rejected;
            s["ended_by"] = g.ended_by;
            s["fault"] = g.fault.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(g.fault);
            s["window"] = window_json(g.window);
            segs.push_back(std::move(s));
        }
        j["segments"] = std::move(segs);
        j["experiment"] = r.experiment ? experiment_json(*r.experiment) : nlohmann::ordered_json(nullptr);
        j["recording"] = r.recording;
        if (!r.recording) {
            j["error"] = r.error;
        } else {
            j["weighting_source"] = r.weighting_source;
            j["backend"] = r.backend.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(r.backend);
            j["rate_hz"] = finite_json(r.rate_hz);
            j["ticks"] = r.ticks;
            j["damaged"] = r.damaged;
            j["xR"] = finite_json(r.xR);
            j["tyre"] = {{"kt", finite_json(r.tyre.kt)},
                         {"ms", finite_json(r.tyre.ms)},
                         {"mu", finite_json(r.tyre.mu)},
                         {"g", finite_json(r.tyre.g)},
                         {"source", r.tyre.source}};
            j["measured"] = {{"chassis", r.channels.chassis},
                             {"wheel", r.channels.wheel},
                             {"road", r.channels.road},
                             {"accel", r.channels.accel}};
        }
        j["warnings"] = r.warnings;
        all.push_back(std::move(j));
    }
    nlohmann::ordered_json out;
    out["recordings"] = std::move(all);
    return out;
}

}  // namespace suspd::daemon
