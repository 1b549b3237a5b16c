// Fixed-bin latency histogram.
#include "suspd/daemon/histogram.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

namespace suspd::daemon {

static_assert(LatencyHistogram::kFineBins ==
              static_cast<std::size_t>(LatencyHistogram::kFineEndUs / LatencyHistogram::kFineWidthUs + 0.5));
static_assert(LatencyHistogram::kCoarseBins ==
              static_cast<std::size_t>((LatencyHistogram::kCoarseEndUs - LatencyHistogram::kFineEndUs) /
                                           LatencyHistogram::kCoarseWidthUs + 0.5));

void to_json(nlohmann::json& j, const LatencyFigures& f) {
    j = nlohmann::json{{"count", f.count}, {"min_us", f.min_us},   {"mean_us", f.mean_us},
                       {"p99_us", f.p99_us}, {"p999_us", f.p999_us}, {"max_us", f.max_us}};
}

LatencyHistogram::LatencyHistogram() : bins_(kBins, 0) {}

std::size_t LatencyHistogram::bin_index(double us) noexcept {
    if (!(us > 0.0)) return 0;  // negatives (and 0) go to the first bin
    if (us < kFineEndUs) {
        // Multiply by 10 rather than divide by 0.1: 990.0 * 10 is exactly 9900, 990.0 / 0.1 is not.
        const auto i = static_cast<std::size_t>(us * (1.0 / kFineWidthUs));
        return std::min(i, kFineBins - 1);
    }
    if (us < kCoarseEndUs) {
        const auto i = static_cast<std::size_t>((us - kFineEndUs) / kCoarseWidthUs);
        return kFineBins + std::min(i, kCoarseBins - 1);
    }
    return kBins - 1;
}

double LatencyHistogram::bin_upper_edge(std::size_t i) noexcept {
    // (i+1) / 10 is the nearest double to the decimal edge; (i+1) * 0.1 may not be.
    if (i < kFineBins) return static_cast<double>(i + 1) / (1.0 / kFineWidthUs);
    if (i < kFineBins + kCoarseBins) return kFineEndUs + static_cast<double>(i - kFineBins + 1) * kCoarseWidthUs;
    return INFINITY;
}

void LatencyHistogram::add(double us) noexcept {
    if (!std::isfinite(us)) {
        ++rejected_;
        return;
    }
    ++bins_[bin_index(us)];
    if (count_ == 0) {
        min_ = max_ = us;
    } else {
        min_ = std::min(min_, us);
        max_ = std::max(max_, us);
    }
    ++count_;
    sum_ += us;
}

void LatencyHistogram::merge(const LatencyHistogram& other) noexcept {
    if (other.count_ == 0) {
        rejected_ += other.rejected_;
        return;
    }
    for (std::size_t i = 0; i < kBins; ++i) bins_[i] += other.bins_[i];
    min_ = count_ ? std::min(min_, other.min_) : other.min_;
    max_ = count_ ? std::max(max_, other.max_) : other.max_;
    count_ += other.count_;
    rejected_ += other.rejected_;
    sum_ += other.sum_;
}

void LatencyHistogram::reset() noexcept {
    std::fill(bins_.begin(), bins_.end(), 0);
    count_ = rejected_ = 0;
    sum_ = min_ = max_ = 0;
}

double LatencyHistogram::percentile(double q) const noexcept {
    if (count_ == 0 || !(q > 0.0)) return min();
    if (q >= 1.0) return max_;
    // Nearest rank: the ceil(q N)-th smallest sample. A decimal q is not exact in binary
    // (0.9 is stored as 0.9000000000000000222), so q N is taken down by a hair before the
    // ceiling: 0.9 * 1000 gives rank 900, not 901.
    const long double exact = static_cast<long double>(q) * static_cast<long double>(count_);
    auto rank = static_cast<std::uint64_t>(std::ceil(exact - 1e-9L));
    rank = std::clamp<std::uint64_t>(rank, 1, count_);
    std::uint64_t cum = 0;
    for (std::size_t i = 0; i < kBins; ++i) {
        cum += bins_[i];
        if (cum >= rank) return std::clamp(bin_upper_edge(i), min_, max_);
    }
    return max_;
}

LatencyFigures LatencyHistogram::figures() const noexcept {
    LatencyFigures f;
    f.count = count_;
    f.min_us = min();
    f.mean_us = mean();
    f.p99_us = percentile(0.99);
    f.p999_us = percentile(0.999);
    f.max_us = max();
    return f;
}

}  // namespace suspd::daemon
