// `suspd report`: armed segments of a recording and their metrics from the measured signals.
#include "suspd/offline/report.hpp"

#include "suspd/offline/recorded_config.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>

#include <yaml-cpp/yaml.h>

#include "suspd/config/daemon_config.hpp"
#include "suspd/config/scenario.hpp"
#include "suspd/control/types.hpp"
#include "suspd/recording/recording.hpp"
#include "suspd/sim/plant.hpp"

namespace suspd::daemon {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------- decimation helpers
void merge_into(TraceDecimator::Values& lo, TraceDecimator::Values& hi, const TraceDecimator::Values& lo2,
                const TraceDecimator::Values& hi2) {
    for (std::size_t c = 0; c < TraceDecimator::kChannels; ++c) {
        lo[c] = std::fmin(lo[c], lo2[c]);  // fmin/fmax: NaN only when both are
        hi[c] = std::fmax(hi[c], hi2[c]);
    }
}

}  // namespace

TraceDecimator::TraceDecimator(std::size_t max_buckets) : max_(std::max<std::size_t>(max_buckets, 1)) {
    buckets_.reserve(2 * max_);
}

void TraceDecimator::add(double t, const Values& v) {
    ++samples_;
    if (!buckets_.empty() && buckets_.back().n < width_) {
        Bucket& b = buckets_.back();
        b.t1 = t;
        merge_into(b.lo, b.hi, v, v);
        ++b.n;
        return;
    }
    if (buckets_.size() == 2 * max_) {  // all full: pair them up, twice as wide
        for (std::size_t i = 0; i < max_; ++i) {
            Bucket m = buckets_[2 * i];
            const Bucket& r = buckets_[2 * i + 1];
            m.t1 = r.t1;
            merge_into(m.lo, m.hi, r.lo, r.hi);
            m.n += r.n;
            buckets_[i] = m;
        }
        buckets_.resize(max_);
        width_ *= 2;
    }
    buckets_.push_back({t, t, v, v, 1});
}

std::vector<TraceDecimator::Point> TraceDecimator::points() const {
    std::vector<Point> out;
    out.reserve(2 * buckets_.size());
    for (const Bucket& b : buckets_) {
        out.push_back({b.t0, b.lo});
        if (b.n > 1) out.push_back({b.t1, b.hi});
    }
    return out;
}

namespace {

// ---------------------------------------------------------------- header and config
std::string string_at(const nlohmann::json& j, const char* key) {
    const auto it = j.find(key);
    return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

double number_at(const nlohmann::json& j, const char* key) {
    const auto it = j.find(key);
    return it != j.end() && it->is_number() ? it->get<double>() : kNaN;
}

std::string controller_name(std::uint8_t c) {
    return c <= static_cast<std::uint8_t>(control::ControllerKind::SmcNdob)
               ? control::to_string(static_cast<control::ControllerKind>(c))
               : "controller " + std::to_string(c);
}

std::string fault_name(FaultCause c) {
    const std::string n = to_string(c);
    return n != "?" ? n : "cause " + std::to_string(static_cast<unsigned>(c));
}

// A channel counts as measured when the config's `channels:` section names it (a config
// without the section has the default wiring: all four).
MeasuredChannels measured_channels(const YAML::Node& root) {
    MeasuredChannels m;
    const YAML::Node ch = root.IsMap() ? root["channels"] : YAML::Node();
    if (!ch || !ch.IsMap()) return m;
    auto has = [&ch](const char* key) {
        const YAML::Node n = ch[key];
        if (!n || n.IsNull()) return false;
        if (n.IsScalar()) return n.Scalar() != "none" && !n.Scalar().empty();
        if (n.IsMap()) {
            const YAML::Node type = n["type"];
            if (type && type.IsScalar() && type.Scalar() == "none") return false;
        }
        return true;
    };
    m.chassis = has("chassis");
    m.wheel = has("wheel");
    m.road = has("road");
    m.accel = has("accel");
    return m;
}

struct Setup {
    double rate_hz = 0.0;
    double xR = 0.04;
    TyreModel tyre;
    MeasuredChannels channels;
    control::Weighting weighting = control::Weighting::Iso2631Wk;
    std::string weighting_source = "default";
};

// What the header and its config give: rate, channels, weighting, rattle space, tyre.
Setup setup_from_header(RecordingReport& rep, const std::string& header, const ReportOptions& opt) {
    Setup s;
    const nlohmann::json j = nlohmann::json::parse(header, nullptr, false);
    nlohmann::json h = j.is_object() ? j : nlohmann::json::object();
    if (!j.is_object()) rep.warnings.push_back("the header is not a JSON object: defaults assumed");
    rep.backend = string_at(h, "backend");
    rep.suspd_version = string_at(h, "suspd_version");

    // The config: the loaded DaemonConfig for the values, the YAML for what it names.
    config::DaemonConfig cfg;  // defaults when there is none
    bool have_cfg = false;
    std::string cfg_weighting;
    const std::string text = string_at(h, "config");
    if (text.empty()) {
        rep.warnings.push_back("the header holds no config: the default wiring, design model and rattle space assumed");
    } else {
        YAML::Node root;
        bool parsed = false;
        try {
            root = YAML::Load(text);
            parsed = true;
        } catch (const std::exception& e) {
            rep.warnings.push_back(std::string("the header's config is not YAML (") + e.what() + "): defaults assumed");
        }
        if (parsed) {
            s.channels = measured_channels(root);
            try {
                const YAML::Node m = root.IsMap() ? root["metrics"] : YAML::Node();
                const YAML::Node w = m && m.IsMap() ? m["weighting"] : YAML::Node();
                if (w && w.IsScalar()) cfg_weighting = w.Scalar();
            } catch (const std::exception&) {
            }
            try {
                cfg = load_recorded_config(text);
                have_cfg = true;
            } catch (const std::exception& e) {
                rep.warnings.push_back(std::string("the recording's config does not load here (") + e.what() +
                                       "): the design model and rattle space defaults assumed");
            }
        }
    }
    if (rep.backend.empty()) rep.backend = have_cfg ? cfg.backend : std::string();

    // Rate: the header's, else the config's loop rate.
    const double hr = number_at(h, "rate_hz");
    if (std::isfinite(hr) && hr > 0.0 && hr <= 1e6) {
        s.rate_hz = hr;
    } else {
        s.rate_hz = cfg.loop.rate_hz;
        rep.warnings.push_back("the header has no usable rate_hz: " + std::to_string(s.rate_hz) + " Hz (the config's) assumed");
    }

    // Weighting: the option, else the config's metrics.weighting, else ISO 2631 Wk.
    if (!opt.weighting.empty()) {
        if (!control::parse_weighting(opt.weighting.c_str(), s.weighting))
            throw std::invalid_argument("unknown weighting " + opt.weighting);
        s.weighting_source = "--weighting";
    } else if (!cfg_weighting.empty()) {
        // The loader's value (validated) when the config loaded; else the text's word.
        if (have_cfg) {
            s.weighting = cfg.metrics_weighting;
            s.weighting_source = "config";
        } else if (control::parse_weighting(cfg_weighting.c_str(), s.weighting)) {
            s.weighting_source = "config";
        } else {
            rep.warnings.push_back("the config's metrics.weighting '" + cfg_weighting + "' is unknown: iso2631-wk used");
        }
    }

    // Rattle space and tyre. The sim backend's plant is the scenario's (the truth the
    // recorded run saw); on the bench the config's design model gives the sprung mass and
    // the rattle space is the supervisor's; kt and mu are in no daemon config, so Table 1's.
    const sim::PlantParams table1{};
    s.xR = cfg.supervisor.rattle_space;
    s.tyre = {table1.kt, cfg.model.ms0, table1.mu, table1.g,
              std::string(have_cfg ? "ms0 of the config's design model" : "ms0 of the default design model") +
                  "; kt and mu of Table 1, which no daemon config key holds"};
    if (rep.backend == "sim" && have_cfg) {
        try {
            const config::Scenario sc = config::load_scenario(cfg.sim.scenario);
            s.xR = sc.plant.xR;
            s.tyre = {sc.plant.kt, sc.plant.ms0, sc.plant.mu, sc.plant.g,
                      "the plant of scenario " + sc.name + ", which the sim backend ran"};
        } catch (const std::exception& e) {
            rep.warnings.push_back("scenario " + cfg.sim.scenario + " does not load here (" + e.what() +
                                   "): the design model and Table 1 used for the tyre");
        }
    }
    if (!(std::isfinite(s.xR) && s.xR > 0.0)) s.xR = 0.04;

    // A weighting the rate cannot carry (the Annex A filters need fs well above their
    // 100 Hz band limit): Eq. (46), which any rate can, said so.
    try {
        (void)control::MetricsAccumulator(s.rate_hz, s.xR, s.weighting);
    } catch (const std::exception& e) {
        rep.warnings.push_back(std::string(control::to_string(s.weighting)) + " at " + std::to_string(s.rate_hz) +
                               " Hz: " + e.what() + "; paper-eq46 used");
        s.weighting = control::Weighting::PaperEq46;
        s.weighting_source += ", fallback";
        (void)control::MetricsAccumulator(s.rate_hz, s.xR, s.weighting);  // throws: the recording is unusable
    }
    return s;
}

std::optional<double> finite_or_none(double v) {
    return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

// ---------------------------------------------------------------- segments
class SegmentBuilder {
public:
    SegmentBuilder(RecordingReport& rep, const Setup& s, const ReportOptions& opt) : rep_(rep), s_(s), opt_(opt) {
        load_ = (s.tyre.ms + s.tyre.mu) * s.tyre.g;
        if (!(std::isfinite(load_) && load_ > 0.0)) load_ = 1.0;
    }

    void tick(const TickRecord& r) {
        if (rep_.ticks == 0) first_t_ns_ = r.t_ns;
        const bool consecutive = rep_.ticks > 0 && r.tick == prev_tick_ + 1;
        if (rep_.ticks > 0 && r.tick > prev_tick_ + 1) missing_ += r.tick - prev_tick_ - 1;
        if (rep_.ticks > 0 && r.tick <= prev_tick_) ++out_of_order_;
        ++rep_.ticks;
        prev_tick_ = r.tick;
        if (open_) {
            const char* why = nullptr;
            if (!consecutive) why = "tick gap";
            else if (r.state == LoopState::Fault) why = "fault";
            else if (r.state != LoopState::Armed) why = "disarm";
            else if (r.controller != open_->seg.controller_id) why = "controller change";
            if (why != nullptr) close(why, r.state == LoopState::Fault ? fault_name(r.fault) : std::string());
        }
        if (r.state != LoopState::Armed) return;
        const double t = (static_cast<double>(r.t_ns) - static_cast<double>(first_t_ns_)) * 1e-9;
        if (!open_) {
            open_.emplace(s_, opt_);
            open_->seg.controller_id = r.controller;
            open_->seg.controller = controller_name(r.controller);
            open_->seg.t0 = t;
            open_->seg.first_tick = r.tick;
        }
        Open& o = *open_;
        o.seg.t1 = t;
        o.seg.last_tick = r.tick;
        ++o.seg.ticks;
        o.seg.missed_slots += r.missed;

        const MeasuredChannels& ch = s_.channels;
        control::MetricsSample m;
        m.acc = ch.accel ? r.acc : 0.0;
        m.x1 = ch.chassis ? r.x_chassis : 0.0;
        m.deflection = ch.chassis && ch.wheel ? r.x_chassis - r.x_wheel : 0.0;
        double ft = 0.0;
        if (ch.wheel && ch.road) {
            const double free = s_.tyre.kt * (r.x_wheel - r.x_road);  // Eq. (4)
            ft = std::fmin(free, load_);                                // Eq. (5), lift-off
            m.liftoff = free >= load_;
        }
        m.tire_force = ft;
        m.static_load = load_;
        m.saturated = r.saturated != 0;
        o.metrics.add(m);
        if (o.trace) {
            o.trace->add(t - o.seg.t0, {ch.accel ? r.acc : kNaN, ch.chassis ? r.x_chassis : kNaN,
                                        ch.chassis && ch.wheel ? m.deflection / s_.xR : kNaN,
                                        ch.wheel && ch.road ? ft / load_ : kNaN, ch.road ? r.x_road : kNaN, r.u_out});
        }
    }

    void finish() {
        if (open_) close("end", {});
        if (missing_ > 0 || out_of_order_ > 0) {
            rep_.damaged = true;
            std::string w = std::to_string(missing_) + " tick(s) missing";
            if (out_of_order_ > 0) w += ", " + std::to_string(out_of_order_) + " out of order";
            rep_.warnings.push_back(w + " (segments end at each gap)");
        }
    }

private:
    struct Open {
        Open(const Setup& s, const ReportOptions& opt) : metrics(s.rate_hz, s.xR, s.weighting) {
            if (opt.traces) trace.emplace(opt.trace_buckets);
        }
        Segment seg;
        control::MetricsAccumulator metrics;
        std::optional<TraceDecimator> trace;
    };

    void close(const char* why, std::string fault) {
        Open& o = *open_;
        Segment& g = o.seg;
        g.ended_by = why;
        g.fault = std::move(fault);
        g.rejected = o.metrics.rejected();
        const MeasuredChannels& ch = s_.channels;
        if (o.metrics.samples() > 0) {
            const control::Metrics m = o.metrics.result();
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
        if (o.trace) g.trace = o.trace->points();
        rep_.segments.push_back(std::move(g));
        open_.reset();
    }

    RecordingReport& rep_;
    const Setup& s_;
    const ReportOptions& opt_;
    double load_ = 1.0;
    std::int64_t first_t_ns_ = 0;
    std::uint64_t prev_tick_ = 0, missing_ = 0, out_of_order_ = 0;
    std::optional<Open> open_;
};

void analyse(RecordingReport& rep, const ReportOptions& opt) {
    RecordingReader reader;
    if (!reader.open(rep.path)) {
        rep.error = reader.error();
        // The reader's message starts with the path, which every output already names.
        const std::string prefix = rep.path + ": ";
        if (rep.error.compare(0, prefix.size(), prefix) == 0) rep.error.erase(0, prefix.size());
        return;
    }
    rep.recording = true;
    const Setup s = setup_from_header(rep, reader.header_json(), opt);
    rep.rate_hz = s.rate_hz;
    rep.xR = s.xR;
    rep.tyre = s.tyre;
    rep.channels = s.channels;
    rep.weighting = s.weighting;
    rep.weighting_source = s.weighting_source;

    SegmentBuilder b(rep, s, opt);
    const ReadStatus& st = reader.for_each([&b](const TickRecord& t) { b.tick(t); }, {});
    b.finish();
    if (!st.gaps.empty()) {
        rep.damaged = true;
        rep.warnings.push_back(std::to_string(st.gaps.size()) + " damaged region(s), " + std::to_string(st.gap_bytes) +
                               " bytes, skipped");
    }
    if (st.tail != TailState::Clean) {
        rep.damaged = true;
        rep.warnings.push_back(std::string("the file ends ") + to_string(st.tail) +
                               (st.message.empty() ? std::string() : " (" + st.message + ")") +
                               ": reported as far as it reads");
    }
}

// ---------------------------------------------------------------- output
nlohmann::ordered_json opt_json(const std::optional<double>& v) {
    return v && std::isfinite(*v) ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json finite_json(double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

struct MetricRow {
    const char* key;
    const char* label;
    std::optional<double> Segment::*field;
    const char* fmt;
};
constexpr MetricRow kMetricRows[] = {
    {"rms_acc", "rms_acc [m/s^2]", &Segment::rms_acc, "%.4f"},
    {"rms_acc_w", "rms_acc_w [m/s^2]", &Segment::rms_acc_w, "%.4f"},
    {"crest_factor", "crest_factor [-]", &Segment::crest_factor, "%.3f"},
    {"mtvv", "mtvv [m/s^2]", &Segment::mtvv, "%.4f"},
    {"vdv", "vdv [m/s^1.75]", &Segment::vdv, "%.4f"},
    {"peak_acc", "peak_acc [m/s^2]", &Segment::peak_acc, "%.4f"},
    {"peak_x1", "peak_x1 [m]", &Segment::peak_x1, "%.5f"},
    {"peak_rsd", "peak_rsd [-]", &Segment::peak_rsd, "%.4f"},
    {"peak_rtf", "peak_rtf [-]", &Segment::peak_rtf, "%.4f"},
};

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

}  // namespace

RecordingReport analyse_recording(const std::string& path, const ReportOptions& opt) {
    RecordingReport rep;
    rep.path = path;
    try {
        analyse(rep, opt);
    } catch (const std::exception& e) {
        // Whatever the file holds: a report of what was read, never a crash.
        if (rep.recording) rep.warnings.push_back(std::string("reading stopped: ") + e.what());
        else rep.error = e.what();
        rep.damaged = rep.recording;
    }
    return rep;
}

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
            for (const MetricRow& row : kMetricRows) s[row.key] = opt_json(g.*row.field);
            s["sat_frac"] = finite_json(g.sat_frac);
            s["liftoff_frac"] = opt_json(g.liftoff_frac);
            s["ticks"] = g.ticks;
            s["first_tick"] = g.first_tick;
            s["last_tick"] = g.last_tick;
            s["missed_slots"] = g.missed_slots;
            s["rejected"] = g.rejected;
            s["ended_by"] = g.ended_by;
            s["fault"] = g.fault.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(g.fault);
            segs.push_back(std::move(s));
        }
        j["segments"] = std::move(segs);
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
        std::snprintf(line, sizeof line, "[%zu] %s: backend %s, %.0f Hz, %llu ticks, weighting %s (%s), %zu armed segment(s)\n",
                      i + 1, r.path.c_str(), r.backend.empty() ? "?" : r.backend.c_str(), r.rate_hz,
                      static_cast<unsigned long long>(r.ticks), control::to_string(r.weighting),
                      r.weighting_source.c_str(), r.segments.size());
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
        if (r.segments.empty()) out += "    no armed segment\n";
        const Segment* passive = nullptr;
        for (const Segment& g : r.segments)
            if (g.controller == "passive") {
                passive = &g;
                break;
            }
        for (std::size_t k = 0; k < r.segments.size(); ++k) {
            const Segment& g = r.segments[k];
            cols.push_back({i, &g, passive != &g ? passive : nullptr,
                            std::to_string(i + 1) + "." + std::to_string(k + 1) + " " + g.controller});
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
