// The live telemetry's lines, from the loop's records: min/max decimation into buckets,
// a FRAME line every 1/frame_hz s of ticks and a STATS line every 1/stats_hz s (counted
// in ticks, so replayed and simulated time read right). The wire format is the control
// protocol's subscribe stream (control_protocol.hpp). A segment is a run of ticks under
// one state and controller; its metrics are fed exactly as the report feeds its segments,
// so the page's figures are the report's.
//
// \note Not real-time: it allocates (the lines). It runs on the telemetry thread.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "suspd/config/metric_plant.hpp"
#include "suspd/control/metrics.hpp"
#include "suspd/realtime/histogram.hpp"
#include "suspd/realtime/tick_record.hpp"

namespace suspd::daemon {

struct TelemetryOptions {
    double rate_hz = 1000.0;   // the loop's
    double points_hz = 200.0;  // min/max buckets per second
    double frame_hz = 20.0;    // FRAME lines per second
    double stats_hz = 1.0;     // STATS lines per second
    std::size_t queue_ticks = 0;  // records the queue holds; 0: 2 s of ticks (at least 1 s is taken)
    config::MetricPlant plant;
    control::Weighting weighting = control::Weighting::Iso2631Wk;
};

// The coarse latency histogram's bin edges (us): bins [e_i, e_i+1), then one >= the last.
inline constexpr std::array<int, 15> kLatencyEdgesUs = {0, 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000, 100000};

class TelemetryEncoder {
public:
    // The signals of a frame, in its key order.
    enum Signal : std::size_t { Acc, X1, Rsd, Rtf, Road, RoadCmd, Valve, kSignals };
    static constexpr const char* kSignalKeys[kSignals] = {"acc", "x1", "rsd", "rtf", "road", "road_cmd", "valve"};

    // Throws std::invalid_argument for a rate that is not a positive finite number. A
    // weighting the rate cannot carry falls back to paper-eq46 (warning() says so).
    explicit TelemetryEncoder(const TelemetryOptions& opt);

    // Consumes one record; appends the lines it completes (without '\n') to `out`. The
    // lines are numbered from next_seq(). `dropped`: records the queue refused so far.
    void add(const TickRecord& r, std::uint64_t dropped, std::vector<std::string>& out);

    // The seq the next line gets (the hub numbers the same way when it is the only publisher).
    std::uint64_t next_seq() const noexcept { return seq_; }
    void set_next_seq(std::uint64_t s) noexcept { seq_ = s; }

    std::size_t bucket_ticks() const noexcept { return bucket_ticks_; }
    std::size_t frame_ticks() const noexcept { return frame_ticks_; }
    std::size_t stats_ticks() const noexcept { return stats_ticks_; }
    control::Weighting weighting() const noexcept { return weighting_; }
    const std::string& warning() const noexcept { return warning_; }
    // The signals of one record (NaN where it has none).
    std::array<double, kSignals> signals(const TickRecord& r) const noexcept;
    // The same, from the record's metrics sample (tick_metrics.hpp) already made.
    std::array<double, kSignals> signals(const TickRecord& r, const control::MetricsSample& m) const noexcept;

private:
    std::string frame_line(const TickRecord& r, std::uint64_t dropped);
    std::string stats_line(const TickRecord& r, std::uint64_t dropped);
    void close_bucket();

    TelemetryOptions opt_;
    double load_ = 1.0;
    std::size_t bucket_ticks_ = 1, frame_ticks_ = 1, stats_ticks_ = 1;
    std::string warning_;  // before weighting_: its initializer writes it
    control::Weighting weighting_;
    std::uint64_t seq_ = 1;
    std::uint64_t records_ = 0;

    // The open bucket and the closed ones waiting for the next frame.
    std::size_t in_bucket_ = 0;
    std::uint64_t bucket_first_tick_ = 0;
    std::array<double, kSignals> bmin_{}, bmax_{};
    std::vector<double> t_;
    std::array<std::vector<double>, kSignals> min_, max_;

    // The current segment.
    struct Segment {
        bool open = false;
        std::uint64_t index = 0;
        LoopState state = LoopState::Idle;
        std::uint8_t controller = 0;
        std::uint64_t start_tick = 0;
        std::uint64_t ticks = 0;
    } seg_;
    control::MetricsAccumulator metrics_;

    // Since start.
    std::uint64_t overruns_ = 0, missed_ = 0;
    LatencyHistogram latency_;
    std::array<std::uint64_t, kLatencyEdgesUs.size()> hist_{};
};

// "passive", "smc", "smc-ndob", or "controller N" for an unknown id.
std::string telemetry_controller_name(std::uint8_t c);

}  // namespace suspd::daemon
