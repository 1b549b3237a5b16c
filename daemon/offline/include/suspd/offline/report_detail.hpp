// What the report's sources share (report_*.cpp): the recording's set-up, the segment
// accumulator and the two ways of cutting a recording into segments. Not an interface:
// use report.hpp, report_builder.hpp and report_files.hpp.
#pragma once
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "suspd/control/metrics.hpp"
#include "suspd/offline/report.hpp"
#include "suspd/realtime/experiment_marks.hpp"
#include "suspd/realtime/tick_record.hpp"

namespace suspd::daemon::report_detail {

// What the header and its config give.
struct Setup {
    double rate_hz = 0.0;
    double xR = 0.04;
    TyreModel tyre;
    MeasuredChannels channels;
    control::Weighting weighting = control::Weighting::Iso2631Wk;
    std::string weighting_source = "default";
    double load = 1.0;  // N, (ms + mu) g: the static tyre load of Eq. (A.2)
};
// Fills rep's header fields and warnings. Throws std::invalid_argument for an unknown
// opt.weighting (and whatever MetricsAccumulator throws for a rate nothing can take).
Setup setup_from_header(RecordingReport& rep, std::string_view header, const ReportOptions& opt);

std::string controller_name(std::uint8_t c);
std::string fault_name(FaultCause c);

// The metrics (and the decimated trace) of one segment's ticks.
class SegmentAccumulator {
public:
    // head: what is known when the segment opens (controller, window); t0, first_tick and
    // controller_id come from the first add().
    SegmentAccumulator(const Setup& s, const ReportOptions& opt, Segment head);
    void add(const TickRecord& r, double t);
    std::uint64_t ticks() const noexcept { return seg_.ticks; }
    const Segment& segment() const noexcept { return seg_; }
    Segment close(std::string ended_by, std::string fault);

private:
    const Setup& s_;
    Segment seg_;
    control::MetricsAccumulator metrics_;
    std::optional<TraceDecimator> trace_;
};

// A recording without experiment marks: a segment per stretch ARMED under one controller,
// up to a disarm, fault, controller change or tick gap.
class ArmedSegmenter {
public:
    ArmedSegmenter(const Setup& s, const ReportOptions& opt) : s_(s), opt_(opt) {}
    void tick(const TickRecord& r, double t, bool consecutive);
    std::vector<Segment> finish();

private:
    const Setup& s_;
    const ReportOptions& opt_;
    std::vector<Segment> segments_;
    std::optional<SegmentAccumulator> open_;
};

// A recording with experiment marks: a segment per measured window, from its `window
// start` tick up to (excluding) its `window end` tick; cut short at a tick the loop is not
// ARMED in, or at the experiment's end. The summary's counts, name, road and end as the
// marks say (its controllers: summarise()).
class ExperimentSegmenter {
public:
    ExperimentSegmenter(const Setup& s, const ReportOptions& opt, std::vector<std::string>& warnings)
        : s_(s), opt_(opt), warnings_(warnings) {}
    // The mark applies before the tick it is applied at; t: its time, when known.
    void mark(const Mark& m, std::uint64_t tick, std::optional<double> t);
    void tick(const TickRecord& r, double t);
    // The windows; `summarised` of them (the first ones) belong to the summary's experiment.
    std::vector<Segment> finish(ExperimentSummary& summary, std::size_t& summarised);

private:
    struct SegmentInfo {
        int of = 0, rep = 0;
        std::string controller, road;
    };
    void close(bool completed, std::string ended_by, std::string fault);
    ExperimentEnd end_at(std::string reason, std::string fault, int n, std::optional<double> t) const;
    void warn(std::string w);

    const Setup& s_;
    const ReportOptions& opt_;
    std::vector<std::string>& warnings_;
    std::vector<Segment> segments_;
    std::optional<SegmentAccumulator> open_;
    std::optional<Segment> pending_;      // a window started, its first tick not yet seen
    int cut_n_ = 0;                       // the window a non-ARMED tick cut short
    std::map<int, SegmentInfo> info_;     // segment n: its `segment start`
    ExperimentSummary summary_;
    bool started_ = false, ended_ = false, second_ = false;
    std::optional<std::size_t> summarised_;  // windows of the first experiment, once a second starts
    std::size_t warned_ = 0;
};

// A segment's metrics in the order the table's rows and the JSON's keys have.
struct MetricRow {
    const char* key;
    const char* label;
    std::optional<double> Segment::*field;
    const char* fmt;
};
inline constexpr MetricRow kMetricRows[] = {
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

// The figures an experiment compares (the paper's Tables 4/5 and the weighted RMS).
struct ExperimentMetric {
    const char* key;     // JSON
    const char* label;   // the table's row, as the paper names it
    std::optional<double> Segment::*segment;
    MetricSummary ControllerSummary::*summary;
    const char* fmt;
};
inline constexpr ExperimentMetric kExperimentMetrics[] = {
    {"peak_acc", "Peak acc (m/s^2)", &Segment::peak_acc, &ControllerSummary::peak_acc, "%.4f"},
    {"rms_acc", "RMS acc (m/s^2)", &Segment::rms_acc, &ControllerSummary::rms_acc, "%.4f"},
    {"rms_acc_w", "ISO-weighted RMS acc", &Segment::rms_acc_w, &ControllerSummary::rms_acc_w, "%.4f"},
    {"peak_x1", "Peak x1 (m)", &Segment::peak_x1, &ControllerSummary::peak_x1, "%.5f"},
    {"peak_rsd", "Peak RSD", &Segment::peak_rsd, &ControllerSummary::peak_rsd, "%.4f"},
    {"peak_rtf", "Peak RTF", &Segment::peak_rtf, &ControllerSummary::peak_rtf, "%.4f"},
};

// Per controller, in the order the windows first name them: the means over its completed
// windows (the first `n` of windows), their spread, the change against passive.
void summarise(ExperimentSummary& summary, const std::vector<Segment>& windows, std::size_t n);

// The change of x against passive p, in % ((x - p) / p * 100); none when p is 0.
std::optional<double> change_pct(const std::optional<double>& x, const std::optional<double>& p);

}  // namespace suspd::daemon::report_detail
