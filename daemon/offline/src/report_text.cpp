// `suspd report`: the table of the segments, and an experiment's in the layout of the
// paper's Tables 4 and 5 (the paper's own after it, for its roads).
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "suspd/offline/report_detail.hpp"
#include "suspd/offline/report_paper.hpp"

namespace suspd::daemon {

using report_detail::ExperimentMetric;
using report_detail::kExperimentMetrics;
using report_detail::kMetricRows;
using report_detail::MetricRow;

namespace {

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

// "(−43.6 %)": the sign as the paper's prose prints it (a minus sign, not a hyphen).
std::string pct_text(double p) {
    const std::string mag = fmt("%.1f", std::fabs(p));
    const bool zero = mag == "0.0";
    return std::string("(") + (zero ? "" : p < 0 ? "\u2212" : "+") + mag + " %)";
}

// Width on a terminal: UTF-8 continuation bytes take no column.
std::size_t columns(const std::string& s) {
    std::size_t n = 0;
    for (const char c : s) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
    return n;
}

std::string pad_left(const std::string& s, std::size_t w) {
    const std::size_t n = columns(s);
    return n >= w ? " " + s : std::string(w - n, ' ') + s;
}

std::string pad_right(const std::string& s, std::size_t w) {
    const std::size_t n = columns(s);
    return n >= w ? s + " " : s + std::string(w - n, ' ');
}

// The weighting as the row's label names it.
const char* weighting_short(control::Weighting w) {
    switch (w) {
        case control::Weighting::Iso2631Wk: return "Wk";
        case control::Weighting::Iso2631Wd: return "Wd";
        case control::Weighting::PaperEq46: return "Eq. (46)";
    }
    return "?";
}

const char* weighting_long(control::Weighting w) {
    switch (w) {
        case control::Weighting::Iso2631Wk: return "ISO 2631-1:1997 Wk (Annex A)";
        case control::Weighting::Iso2631Wd: return "ISO 2631-1:1997 Wd (Annex A)";
        case control::Weighting::PaperEq46: return "the paper's 4th-order fit of the ISO weighting, Eq. (46)";
    }
    return "?";
}

std::string row_label(const ExperimentMetric& m, control::Weighting w) {
    if (std::string(m.key) != "rms_acc_w") return m.label;
    return std::string(m.label) + ", " + weighting_short(w) + " (m/s^2)";
}

constexpr std::size_t kLabelW = 34, kCellW = 20;

// How the experiment ended, and where.
std::string end_text(const RecordingReport& r, const ExperimentSummary& e) {
    const ExperimentEnd& end = e.end;
    const Segment* at = nullptr;
    for (const Segment& g : r.segments)
        if (g.window && end.segment > 0 && g.window->n == end.segment) at = &g;
    std::string where;
    if (end.segment > 0) {
        where = " in segment " + std::to_string(end.segment);
        if (e.segments > 0) where += " of " + std::to_string(e.segments);
        if (!end.controller.empty()) where += " (" + end.controller + ", repetition " + std::to_string(end.rep) + ")";
        if (at == nullptr && end.reason != "done") where += ", before its window";
    }
    if (end.t) where += fmt(" at %.2f s", *end.t);
    std::string s = "ended: ";
    if (end.reason == "done") {
        s += "done";
        if (end.t) s += fmt(" at %.2f s", *end.t);
    } else if (end.reason == "fault") {
        s += "FAULT" + (end.fault.empty() ? std::string() : " (" + end.fault + ")") + where;
    } else if (end.reason == "unfinished") {
        s += "the recording ends before the experiment's end" + where;
    } else {
        s += end.reason + where;
    }
    if (at != nullptr && !at->window->completed)
        s += "; that window is cut short after " + fmt("%.2f", at->t1 - at->t0) + " s (kept, not in the means)";
    if (end.reason != "done")
        s += r.segments.empty() ? "; no window was measured" : "; the windows measured are kept";
    return s + "\n";
}

}  // namespace

std::string experiment_text(const RecordingReport& r) {
    if (!r.experiment) return {};
    const ExperimentSummary& e = *r.experiment;
    std::string out = "experiment " + (e.name.empty() ? std::string("(unnamed)") : e.name) + ", road " +
                      (e.road.empty() ? std::string("?") : e.road);
    if (e.segments > 0) out += ": " + std::to_string(e.segments) + " segment(s)";
    if (e.repetitions > 0) out += ", " + std::to_string(e.repetitions) + " repetition(s)";
    out += "\n" + end_text(r, e) + "\n";

    const std::vector<ControllerSummary>& cs = e.controllers;
    auto header = [&](const std::string& first) {
        std::string h = pad_right(first, kLabelW);
        for (const ControllerSummary& c : cs) h += pad_left(c.controller, kCellW);
        return h + "\n";
    };
    bool passive = false, spread = false;
    for (const ControllerSummary& c : cs) {
        passive = passive || (c.controller == "passive" && c.repetitions > 0);
        for (const ExperimentMetric& m : kExperimentMetrics) spread = spread || (c.*m.summary).min.has_value();
    }
    out += header("measure");
    for (const ExperimentMetric& m : kExperimentMetrics) {
        std::string l = pad_right(row_label(m, r.weighting), kLabelW);
        for (const ControllerSummary& c : cs) {
            const MetricSummary& s = c.*m.summary;
            std::string cell = s.mean ? fmt(m.fmt, *s.mean) : std::string("-");
            if (s.mean && s.change_vs_passive_pct && c.controller != "passive")
                cell += " " + pct_text(*s.change_vs_passive_pct);
            l += pad_left(cell, kCellW);
        }
        out += l + "\n";
    }
    std::string l = pad_right("windows averaged", kLabelW);
    for (const ControllerSummary& c : cs)
        l += pad_left(std::to_string(c.repetitions) +
                          (c.cut_short > 0 ? " (+" + std::to_string(c.cut_short) + " cut short)" : std::string()),
                      kCellW);
    out += l + "\n";
    out += std::string("ISO-weighted: ") + weighting_long(r.weighting) +
           (passive ? "; (%): change against passive" : "") + "; means over each controller's completed windows\n";

    if (spread) {
        out += "\n" + header("spread over repetitions (min-max)");
        for (const ExperimentMetric& m : kExperimentMetrics) {
            std::string row = pad_right(row_label(m, r.weighting), kLabelW);
            for (const ControllerSummary& c : cs) {
                const MetricSummary& s = c.*m.summary;
                const std::string cell = s.min && s.max ? fmt(m.fmt, *s.min) + "-" + fmt(m.fmt, *s.max) : "-";
                row += pad_left(cell, kCellW);
            }
            out += row + "\n";
        }
    }

    if (const PaperTable* t = paper_table(e)) {
        out += std::string("\nthe paper's ") + t->name + " (its experiment, " + t->road + "), for comparison:\n";
        std::string h = pad_right("measure", kLabelW);
        for (const char* c : t->controllers) h += pad_left(c, kCellW);
        out += h + "\n";
        for (const ExperimentMetric& m : kExperimentMetrics) {
            // Its rows as the paper names them, without the unit it does not state.
            std::string label = m.label;
            if (const std::size_t u = label.find(" (m/s^2)"); u != std::string::npos) label.erase(u);
            std::string row = pad_right(label, kLabelW);
            for (const char* c : t->controllers) {
                const double* v = paper_value(*t, m.key, c);
                const double* p = paper_value(*t, m.key, "passive");
                std::string cell = v != nullptr ? fmt("%.4f", *v) : std::string("-");
                if (v != nullptr && p != nullptr && v != p) {
                    if (const auto pc = report_detail::change_pct(*v, *p)) cell += " " + pct_text(*pc);
                }
                row += pad_left(cell, kCellW);
            }
            out += row + "\n";
        }
        out += std::string("note: ") + kPaperUnitsNote + "; it has no weighted RMS row\n";
    }
    return out;
}

std::string report_text(const std::vector<RecordingReport>& rs) {
    std::string out;
    char line[512];
    // The recordings, one paragraph each.
    struct Column {
        std::size_t rec;
        const Segment* seg;
        const Segment* passive;  // the recording's first passive segment, if not this one
        std::string name;
    };
    std::vector<Column> cols;
    for (std::size_t i = 0; i < rs.size(); ++i) {
        const RecordingReport& r = rs[i];
        if (!r.recording) {
            std::snprintf(line, sizeof line, "[%zu] %s: not a recording (%s)\n", i + 1, r.path.c_str(), r.error.c_str());
            out += line;
            continue;
        }
        std::snprintf(line, sizeof line, "[%zu] %s: backend %s, %.0f Hz, %llu ticks, weighting %s (%s), %zu %s\n",
                      i + 1, r.path.c_str(), r.backend.empty() ? "?" : r.backend.c_str(), r.rate_hz,
                      static_cast<unsigned long long>(r.ticks), control::to_string(r.weighting),
                      r.weighting_source.c_str(), r.segments.size(),
                      r.experiment ? "experiment window(s)" : "armed segment(s)");
        out += line;
        std::snprintf(line, sizeof line, "    xR %.4g m; tyre kt %.6g N/m, ms %.4g kg, mu %.4g kg (%s)\n", r.xR, r.tyre.kt,
                      r.tyre.ms, r.tyre.mu, r.tyre.source.c_str());
        out += line;
        std::string missing;
        for (auto [name, have] : {std::pair<const char*, bool>{"chassis", r.channels.chassis},
                                  {"wheel", r.channels.wheel}, {"road", r.channels.road}, {"accel", r.channels.accel}})
            if (!have) missing += std::string(missing.empty() ? "" : ", ") + name;
        if (!missing.empty()) out += "    not measured: " + missing + " (what needs it is -)\n";
        for (const std::string& w : r.warnings) out += "    warning: " + w + "\n";
        if (r.segments.empty()) out += r.experiment ? "    no measured window\n" : "    no armed segment\n";
        if (r.experiment) out += "\n" + experiment_text(r) + "\n";
        const Segment* passive = nullptr;
        for (const Segment& g : r.segments)
            if (g.controller == "passive") {
                passive = &g;
                break;
            }
        for (std::size_t k = 0; k < r.segments.size(); ++k) {
            const Segment& g = r.segments[k];
            std::string name = std::to_string(i + 1) + "." + std::to_string(k + 1) + " " + g.controller;
            if (g.window && r.experiment && r.experiment->repetitions > 1) name += " r" + std::to_string(g.window->rep);
            cols.push_back({i, &g, passive != &g ? passive : nullptr, std::move(name)});
        }
    }
    if (cols.empty()) return out;

    constexpr int kW = 22;
    auto row = [&](const char* label, auto cell) {
        std::snprintf(line, sizeof line, "%-20s", label);
        out += line;
        for (const Column& c : cols) {
            std::snprintf(line, sizeof line, "%*s", kW, cell(c).c_str());
            out += line;
        }
        out += "\n";
    };
    out += "\n";
    row("measure", [](const Column& c) { return c.name; });
    row("t0 [s]", [](const Column& c) { return fmt("%.3f", c.seg->t0); });
    row("t1 [s]", [](const Column& c) { return fmt("%.3f", c.seg->t1); });
    row("ticks", [](const Column& c) { return std::to_string(c.seg->ticks); });
    for (const MetricRow& m : kMetricRows) {
        row(m.label, [&m](const Column& c) {
            const std::optional<double>& v = c.seg->*m.field;
            if (!v) return std::string("-");
            std::string s = fmt(m.fmt, *v);
            if (c.passive != nullptr) {
                const std::optional<double>& p = c.passive->*m.field;
                if (p && *p != 0.0) s += fmt(" (%+.1f%%)", 100.0 * (*v - *p) / *p);
            }
            return s;
        });
    }
    row("sat_frac [-]", [](const Column& c) { return fmt("%.4f", c.seg->sat_frac); });
    row("liftoff_frac [-]",
        [](const Column& c) { return c.seg->liftoff_frac ? fmt("%.4f", *c.seg->liftoff_frac) : std::string("-"); });
    row("ended by", [](const Column& c) {
        return c.seg->fault.empty() ? c.seg->ended_by : c.seg->ended_by + ": " + c.seg->fault;
    });
    bool pct = false;
    for (const Column& c : cols) pct = pct || c.passive != nullptr;
    if (pct) out += "\n(%): change against the first passive segment of the same recording\n";
    return out;
}

}  // namespace suspd::daemon
