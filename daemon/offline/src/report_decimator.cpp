// The figure's traces: min/max decimation into a bounded number of buckets.
#include <algorithm>
#include <cmath>

#include "suspd/offline/report.hpp"

namespace suspd::daemon {

namespace {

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

}  // namespace suspd::daemon
