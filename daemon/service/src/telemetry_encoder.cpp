#include "suspd/service/telemetry_encoder.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "suspd/control/types.hpp"
#include "suspd/realtime/tick_metrics.hpp"

namespace suspd::daemon {
namespace {

using nlohmann::ordered_json;  // the contract's key order, for a reader of raw lines
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::size_t ticks_per(double rate_hz, double per_s, const char* what) {
    if (!(std::isfinite(per_s) && per_s > 0.0))
        throw std::invalid_argument(std::string("telemetry: ") + what + " must be a positive number");
    const double n = std::round(rate_hz / per_s);
    return n < 1.0 ? 1 : static_cast<std::size_t>(n);
}

// The weighting asked for, or paper-eq46 when the rate cannot carry it (as the report does).
control::Weighting usable_weighting(const TelemetryOptions& o, std::string& warning) {
    try {
        (void)control::MetricsAccumulator(o.rate_hz, o.plant.xR, o.weighting);
        return o.weighting;
    } catch (const std::exception& e) {
        warning = std::string(control::to_string(o.weighting)) + " at " + std::to_string(o.rate_hz) + " Hz: " +
                  e.what() + "; paper-eq46 used";
        return control::Weighting::PaperEq46;
    }
}

// NaN and infinities are JSON null (nlohmann writes them so); spelled out for clarity.
ordered_json number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

ordered_json numbers(const std::vector<double>& v) {
    ordered_json a = ordered_json::array();
    for (double x : v) a.push_back(number(x));
    return a;
}

ordered_json fault_json(FaultCause c) { return c == FaultCause::None ? ordered_json(nullptr) : ordered_json(to_string(c)); }

}  // namespace

std::string telemetry_controller_name(std::uint8_t c) {
    return c <= static_cast<std::uint8_t>(control::ControllerKind::SmcNdob)
               ? control::to_string(static_cast<control::ControllerKind>(c))
               : "controller " + std::to_string(c);
}

TelemetryEncoder::TelemetryEncoder(const TelemetryOptions& opt)
    : opt_(opt),
      load_(opt.plant.load()),
      weighting_((opt.rate_hz > 0.0 && std::isfinite(opt.rate_hz))
                     ? usable_weighting(opt, warning_)
                     : throw std::invalid_argument("telemetry: rate_hz must be a positive number")),
      metrics_(opt.rate_hz, opt.plant.xR, weighting_) {
    bucket_ticks_ = ticks_per(opt.rate_hz, opt.points_hz, "points_hz");
    frame_ticks_ = ticks_per(opt.rate_hz, opt.frame_hz, "frame_hz");
    stats_ticks_ = ticks_per(opt.rate_hz, opt.stats_hz, "stats_hz");
    const std::size_t per_frame = frame_ticks_ / bucket_ticks_ + 2;
    t_.reserve(per_frame);
    for (std::size_t s = 0; s < kSignals; ++s) {
        min_[s].reserve(per_frame);
        max_[s].reserve(per_frame);
    }
}

std::array<double, TelemetryEncoder::kSignals> TelemetryEncoder::signals(const TickRecord& r) const noexcept {
    return signals(r, tick_metrics_sample(r, opt_.plant.kt, load_));
}

std::array<double, TelemetryEncoder::kSignals> TelemetryEncoder::signals(const TickRecord& r,
                                                                       const control::MetricsSample& m) const noexcept {
    std::array<double, kSignals> v{};
    v[Acc] = m.acc;
    v[X1] = m.x1;
    v[Rsd] = m.deflection / opt_.plant.xR;  // Eq. (A.1)
    v[Rtf] = m.tire_force / load_;          // Eq. (A.2)
    v[Road] = r.x_road;
    v[RoadCmd] = r.road_cmd;
    v[Valve] = r.u_out;
    for (double& x : v)
        if (!std::isfinite(x)) x = kNaN;
    return v;
}

void TelemetryEncoder::close_bucket() {
    t_.push_back(static_cast<double>(bucket_first_tick_) / opt_.rate_hz);
    for (std::size_t s = 0; s < kSignals; ++s) {
        min_[s].push_back(bmin_[s]);
        max_[s].push_back(bmax_[s]);
    }
    in_bucket_ = 0;
}

void TelemetryEncoder::add(const TickRecord& r, std::uint64_t dropped, std::vector<std::string>& out) {
    ++records_;

    // Decimation: fmin/fmax skip a NaN, so a bucket is null only when all of it is.
    const control::MetricsSample m = tick_metrics_sample(r, opt_.plant.kt, load_);
    const auto v = signals(r, m);
    if (in_bucket_ == 0) {
        bucket_first_tick_ = r.tick;
        bmin_.fill(kNaN);
        bmax_.fill(kNaN);
    }
    for (std::size_t s = 0; s < kSignals; ++s) {
        bmin_[s] = std::fmin(bmin_[s], v[s]);
        bmax_[s] = std::fmax(bmax_[s], v[s]);
    }
    if (++in_bucket_ == bucket_ticks_) close_bucket();

    // The segment, fed as the report's SegmentAccumulator feeds its metrics (every channel
    // is measured in a running daemon).
    if (!seg_.open || r.state != seg_.state || r.controller != seg_.controller) {
        if (seg_.open) ++seg_.index;
        seg_.open = true;
        seg_.state = r.state;
        seg_.controller = r.controller;
        seg_.start_tick = r.tick;
        seg_.ticks = 0;
        metrics_.reset();
    }
    ++seg_.ticks;
    metrics_.add(m);

    // Counters and latency, over every record.
    if (r.overruns > 0) ++overruns_;
    missed_ += r.missed;
    const double lat = r.latency_us;
    if (std::isfinite(lat)) {
        latency_.add(lat);
        std::size_t bin = 0;
        while (bin + 1 < kLatencyEdgesUs.size() && lat >= kLatencyEdgesUs[bin + 1]) ++bin;
        ++hist_[bin];  // below 0 (a wake before the deadline) counts in the first bin
    }

    if (records_ % frame_ticks_ == 0) out.push_back(frame_line(r, dropped));
    if (records_ % stats_ticks_ == 0) out.push_back(stats_line(r, dropped));
}

std::string TelemetryEncoder::frame_line(const TickRecord& r, std::uint64_t dropped) {
    ordered_json j;
    j["kind"] = "frame";
    j["seq"] = seq_++;
    j["tick"] = r.tick;
    j["rate_hz"] = opt_.rate_hz;
    j["points_hz"] = opt_.points_hz;
    j["t"] = numbers(t_);
    for (std::size_t s = 0; s < kSignals; ++s) {
        ordered_json sig;
        sig["min"] = numbers(min_[s]);
        sig["max"] = numbers(max_[s]);
        j[kSignalKeys[s]] = std::move(sig);
    }
    j["state"] = to_string(r.state);
    j["controller"] = telemetry_controller_name(r.controller);
    j["fault"] = fault_json(r.fault);
    const control::Metrics m = metrics_.result();
    ordered_json seg;
    seg["index"] = seg_.index;
    seg["state"] = to_string(seg_.state);
    seg["controller"] = telemetry_controller_name(seg_.controller);
    seg["start_tick"] = seg_.start_tick;
    seg["ticks"] = seg_.ticks;
    seg["seconds"] = static_cast<double>(seg_.ticks) / opt_.rate_hz;
    const bool any = metrics_.samples() > 0;
    seg["rms_acc"] = number(any ? m.rms_acc : kNaN);
    seg["wrms_acc"] = number(any ? m.rms_acc_w : kNaN);
    seg["peak_acc"] = number(any ? m.peak_acc : kNaN);
    seg["peak_x1"] = number(any ? m.peak_x1 : kNaN);
    seg["peak_rsd"] = number(any ? m.peak_rsd : kNaN);
    seg["peak_rtf"] = number(any ? m.peak_rtf : kNaN);
    j["segment"] = std::move(seg);
    j["dropped"] = dropped;

    t_.clear();
    for (std::size_t s = 0; s < kSignals; ++s) {
        min_[s].clear();
        max_[s].clear();
    }
    return j.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
}

std::string TelemetryEncoder::stats_line(const TickRecord& r, std::uint64_t dropped) {
    ordered_json j;
    j["kind"] = "stats";
    j["seq"] = seq_++;
    j["tick"] = r.tick;
    j["state"] = to_string(r.state);
    j["controller"] = telemetry_controller_name(r.controller);
    j["fault"] = fault_json(r.fault);
    j["overruns"] = overruns_;
    j["missed_ticks"] = missed_;
    j["dropped"] = dropped;
    const bool any = latency_.count() > 0;
    j["latency_us"] = {{"p50", number(any ? latency_.percentile(0.5) : kNaN)},
                       {"p99", number(any ? latency_.percentile(0.99) : kNaN)},
                       {"max", number(any ? latency_.max() : kNaN)}};
    ordered_json edges = ordered_json::array(), counts = ordered_json::array();
    for (int e : kLatencyEdgesUs) edges.push_back(e);
    for (std::uint64_t c : hist_) counts.push_back(c);
    j["latency_hist"] = {{"edges_us", std::move(edges)}, {"counts", std::move(counts)}};
    return j.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
}

}  // namespace suspd::daemon
