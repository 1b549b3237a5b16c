// `suspd report`: the paper's metrics (MODEL.md §6) per armed segment of a recording, from
// the measured signals (not the estimates), as a table, JSON and the six-panel figure.
// A recording with experiment marks (passive, SMC, SMC-NDOB played on one road) is
// reported per measured window instead, with a summary per controller in the layout of the
// paper's Tables 4 and 5.
//
// A recording is read streaming, block by block: memory is constant apart from the
// decimated traces the figure needs (a fixed number of min/max buckets per segment).
// The same code makes the report live (report_builder.hpp); report_files.hpp writes the
// text, JSON and figure next to a recording.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "suspd/control/metrics.hpp"

namespace suspd::daemon {

struct ReportOptions {
    std::string weighting;            // "paper-eq46" | "iso2631-wk" | "iso2631-wd"; empty: the
                                      // recording config's metrics.weighting, else iso2631-wk
    bool traces = false;              // keep the decimated traces for the figure
    std::size_t trace_buckets = 1000; // min/max buckets per segment trace (2 points each)
};

// Min/max decimation of a stream of samples of unknown length into at most 2*max_buckets
// buckets: when they are all full, neighbours merge and the bucket width doubles. NaN
// (a channel the recording does not have) stays NaN. Constant memory.
class TraceDecimator {
public:
    static constexpr std::size_t kChannels = 6;  // acc, x1, rsd, rtf, zr, u
    using Values = std::array<double, kChannels>;
    struct Point {
        double t;
        Values v;
    };
    explicit TraceDecimator(std::size_t max_buckets = 1000);
    void add(double t, const Values& v);
    // Per bucket, the minima at its first sample's time and the maxima at its last's (one
    // point when the bucket holds one sample), in time order.
    std::vector<Point> points() const;
    std::size_t samples() const noexcept { return samples_; }
    std::size_t buckets() const noexcept { return buckets_.size(); }

private:
    struct Bucket {
        double t0, t1;
        Values lo, hi;
        std::size_t n;
    };
    std::size_t max_;
    std::size_t width_ = 1;  // samples per full bucket
    std::size_t samples_ = 0;
    std::vector<Bucket> buckets_;
};

// Which of the measured signals the recording has (its config's `channels:` section).
struct MeasuredChannels {
    bool chassis = true, wheel = true, road = true, accel = true;
};

// The tyre model behind peak_rtf (Eq. A.2): Ft = min(kt (x_wheel - x_road), (ms + mu) g),
// RTF = Ft / ((ms + mu) g), with the nominal sprung mass (the measurements do not give ms(t)).
struct TyreModel {
    double kt = 0.0, ms = 0.0, mu = 0.0, g = 9.81;
    std::string source;  // where the numbers came from
};

// Where an experiment's measured window came from (its marks, experiment_marks.hpp).
struct ExperimentWindow {
    int n = 0, of = 0;                // segment n of `of`
    int rep = 0;                      // repetition, from 1
    std::string road;
    bool completed = false;           // reached its `window end`; false: cut short (a fault, a
                                      // stop, a disarm, the recording's end): kept, not averaged
};

struct Segment {
    std::string controller;           // "passive", "smc", "smc-ndob" (or "controller N")
    std::uint8_t controller_id = 0;
    double t0 = 0.0, t1 = 0.0;        // s from the recording's first tick: first and last tick
    std::uint64_t first_tick = 0, last_tick = 0, ticks = 0;
    std::uint64_t missed_slots = 0;   // TickRecord::missed summed
    std::string ended_by;             // "disarm", "fault", "controller change", "tick gap", "end";
                                      // a window: "window end", or what cut it short
    std::string fault;                // the fault that ended it, when one did
    // A metric the recording cannot give (a channel it has not) is empty.
    std::optional<double> rms_acc, rms_acc_w, crest_factor, mtvv, vdv, peak_acc, peak_x1, peak_rsd,
        peak_rtf;
    double sat_frac = 0.0;            // ticks with the controller's command clamped
    std::optional<double> liftoff_frac;
    long rejected = 0;                // ticks with a non-finite measurement (not accumulated)
    std::vector<TraceDecimator::Point> trace;  // with ReportOptions::traces; t from t0
    std::optional<ExperimentWindow> window;    // set: an experiment's window, not an armed segment
};

// One of the figures an experiment compares, per controller.
struct MetricSummary {
    std::optional<double> mean;                   // over the controller's completed windows
    std::optional<double> min, max;               // their spread, when there are more than one
    std::optional<double> change_vs_passive_pct;  // (mean - passive) / passive * 100, when passive ran
};

struct ControllerSummary {
    std::string controller;
    int repetitions = 0;              // completed windows (what the means are over)
    int cut_short = 0;                // windows not completed (not in the means)
    MetricSummary peak_acc, rms_acc, rms_acc_w, peak_x1, peak_rsd, peak_rtf;
};

// How an experiment ended: its `experiment end` mark.
struct ExperimentEnd {
    std::string reason;               // "done", "stopped", "disarmed", "fault"; "unfinished":
                                      // the recording holds no `experiment end`
    std::string fault;                // with reason "fault": the cause
    int segment = 0;                  // the segment it stopped in (0: none)
    std::string controller;           // that segment's controller and repetition (its
    int rep = 0;                      // `segment start`), when known
    std::optional<double> t;          // s from the recording's first tick, when known
};

struct ExperimentSummary {
    std::string name;                 // empty when the recording begins after its start
    std::string road;                 // its segments' road
    int segments = 0, repetitions = 0;  // as its start announced
    ExperimentEnd end;
    std::vector<ControllerSummary> controllers;  // in the experiment's order
};

struct RecordingReport {
    std::string path;
    bool recording = false;           // false: not a recording (error says why)
    std::string error;
    std::vector<std::string> warnings;  // damaged file, config that does not load, ...
    bool damaged = false;             // gaps, a torn or corrupt tail, missing ticks
    std::string backend, suspd_version;
    double rate_hz = 0.0;
    control::Weighting weighting = control::Weighting::Iso2631Wk;
    std::string weighting_source;     // "--weighting", "config", "default"
    double xR = 0.04;                 // m, the rattle space of Eq. (A.1)
    TyreModel tyre;
    MeasuredChannels channels;
    std::uint64_t ticks = 0;
    std::vector<Segment> segments;    // with experiment marks: the experiment's windows
    std::optional<ExperimentSummary> experiment;  // set when the recording holds experiment marks
};

// Reads the file twice, its events first (they are few), so the events meet the builder's
// contract however late the recorder wrote them. Never throws on any file: what cannot be
// read is in error / warnings.
RecordingReport analyse_recording(const std::string& path, const ReportOptions& opt = {});

// {"recordings": [{"path", "weighting", "segments": [{"controller", "t0", "t1", "rms_acc", ...}],
// ..., "experiment": {"name", "road", "end", "controllers": [...]} (with experiment marks)}]}
nlohmann::ordered_json report_json(const std::vector<RecordingReport>& rs);
// Measures as rows, one column per segment (with the change against the recording's first
// passive segment when it has one), the recordings side by side; before it, for each
// experiment, the table of the paper's Tables 4/5 (and the paper's own, for its roads).
std::string report_text(const std::vector<RecordingReport>& rs);
// Just the experiment's table (empty when the report holds no experiment).
std::string experiment_text(const RecordingReport& r);

struct FigureResult {
    bool ok = false;
    std::string message;  // why not
};
// The six-panel figure of the segments' traces (analysed with traces = true) through the
// figure script (report_figure.py, matplotlib); of an experiment, one trace per controller
// (its first completed window). `python` empty: $SUSPD_PYTHON, else Debian's python3, else
// python3 on PATH.
FigureResult write_figure(const std::vector<RecordingReport>& rs, const std::string& png,
                          const std::string& python = {});
// Where the figure script is: beside the installed binary (PREFIX/share/suspd), else in
// the source tree this binary was built from. Empty if neither has it.
std::string figure_script_path();

}  // namespace suspd::daemon
