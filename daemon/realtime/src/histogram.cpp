// Fixed-bin latency histogram.
#include "suspd/realtime/histogram.hpp"

#include <algorithm>
#include <cmath>


namespace suspd::daemon {

static_assert(LatencyHistogram::kFineBins ==
              static_cast<std::size_t>(LatencyHistogram::kFineEndUs / LatencyHistogram::kFineWidthUs + 0.5));
static_assert(LatencyHistogram::kCoarseBins ==
              static_cast<std::size_t>((LatencyHistogram::kCoarseEndUs - LatencyHistogram::kFineEndUs) /
                                           LatencyHistogram::kCoarseWidthUs + 0.5));

LatencyHistogram::LatencyHistogram() : bins_(new std::atomic<std::uint64_t>[kBins]) {
    for (std::size_t i = 0; i < kBins; ++i) put<std::uint64_t>(bins_[i], 0);
}

double LatencyHistogram::mean() const noexcept {
    const std::uint64_t n = count();
    return n ? get(sum_) / static_cast<double>(n) : 0.0;
}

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

// The one writer: plain load-then-store on each atomic (no read-modify-write needed).
void LatencyHistogram::add(double us) noexcept {
    if (!std::isfinite(us)) {
        put(rejected_, get(rejected_) + 1);
        return;
    }
    std::atomic<std::uint64_t>& bin = bins_[bin_index(us)];
    put(bin, get(bin) + 1);
    const std::uint64_t n = get(count_);
    put(min_, n == 0 ? us : std::min(get(min_), us));
    put(max_, n == 0 ? us : std::max(get(max_), us));
    put(sum_, get(sum_) + us);
    put(count_, n + 1);
}

void LatencyHistogram::merge(const LatencyHistogram& other) noexcept {
    const std::uint64_t on = other.count(), n = count();
    put(rejected_, get(rejected_) + other.rejected());
    if (on == 0) return;
    for (std::size_t i = 0; i < kBins; ++i) put(bins_[i], get(bins_[i]) + other.bin_count(i));
    put(min_, n ? std::min(get(min_), get(other.min_)) : get(other.min_));
    put(max_, n ? std::max(get(max_), get(other.max_)) : get(other.max_));
    put(sum_, get(sum_) + get(other.sum_));
    put(count_, n + on);
}

void LatencyHistogram::reset() noexcept {
    for (std::size_t i = 0; i < kBins; ++i) put<std::uint64_t>(bins_[i], 0);
    put<std::uint64_t>(count_, 0);
    put<std::uint64_t>(rejected_, 0);
    put(sum_, 0.0);
    put(min_, 0.0);
    put(max_, 0.0);
}

double LatencyHistogram::percentile(double q) const noexcept {
    const std::uint64_t n = count();
    if (n == 0 || !(q > 0.0)) return min();
    const double lo = get(min_), hi = get(max_);
    if (q >= 1.0) return hi;
    // Nearest rank: the ceil(q N)-th smallest sample. A decimal q is not exact in binary
    // (0.9 is stored as 0.9000000000000000222), so q N is taken down by a hair before the
    // ceiling: 0.9 * 1000 gives rank 900, not 901.
    const long double exact = static_cast<long double>(q) * static_cast<long double>(n);
    auto rank = static_cast<std::uint64_t>(std::ceil(exact - 1e-9L));
    rank = std::clamp<std::uint64_t>(rank, 1, n);
    std::uint64_t cum = 0;
    for (std::size_t i = 0; i < kBins; ++i) {
        cum += get(bins_[i]);
        if (cum >= rank) return std::clamp(bin_upper_edge(i), lo, hi);
    }
    return hi;
}

LatencyFigures LatencyHistogram::figures() const noexcept {
    LatencyFigures f;
    f.count = count();
    f.min_us = min();
    f.mean_us = mean();
    f.p99_us = percentile(0.99);
    f.p999_us = percentile(0.999);
    f.max_us = max();
    return f;
}

}  // namespace suspd::daemon
