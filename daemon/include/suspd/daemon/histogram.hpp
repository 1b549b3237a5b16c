// Fixed-bin latency histogram in microseconds.
//
// Bins: 0.1 us wide on [0, 1 ms) (10 000 bins), 100 us wide on [1 ms, 100 ms) (990 bins),
// then one overflow bin. min, max, mean are exact; percentiles come from the bins and
// are reported as the upper edge of the bin holding the rank (so they err high by less
// than one bin width, never low), clamped to the exact [min, max].
//
// Not thread-safe: one thread adds; others see it only through a copy the owner makes
// (or merges) on its own schedule.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace suspd::daemon {

// The figures a status report or bench summary prints; to_json gives
// {"count","min_us","mean_us","p99_us","p999_us","max_us"}.
struct LatencyFigures {
    std::uint64_t count = 0;
    double min_us = 0, mean_us = 0, p99_us = 0, p999_us = 0, max_us = 0;  // all 0 when count == 0
};
void to_json(nlohmann::json& j, const LatencyFigures& f);

class LatencyHistogram {
public:
    static constexpr double kFineWidthUs = 0.1;
    static constexpr double kFineEndUs = 1000.0;
    static constexpr double kCoarseWidthUs = 100.0;
    static constexpr double kCoarseEndUs = 100000.0;
    static constexpr std::size_t kFineBins = 10000;   // kFineEndUs / kFineWidthUs
    static constexpr std::size_t kCoarseBins = 990;   // (kCoarseEndUs - kFineEndUs) / kCoarseWidthUs
    static constexpr std::size_t kBins = kFineBins + kCoarseBins + 1;  // + overflow

    // Allocates the bins once. \note This method is not real-time safe.
    LatencyHistogram();

    // Adds one sample. Negative values (a wake before the deadline) count in bin 0 but keep
    // their exact value in min/mean; non-finite values are refused and counted in rejected().
    // \note Real-time: O(1), no allocation, no lock.
    void add(double us) noexcept;
    // Adds other's samples. \note Real-time: no allocation (O(kBins)).
    void merge(const LatencyHistogram& other) noexcept;
    // \note Real-time: no allocation (O(kBins)).
    void reset() noexcept;

    std::uint64_t count() const noexcept { return count_; }
    std::uint64_t rejected() const noexcept { return rejected_; }
    std::uint64_t overflow() const noexcept { return bins_[kBins - 1]; }
    double min() const noexcept { return count_ ? min_ : 0.0; }
    double max() const noexcept { return count_ ? max_ : 0.0; }
    double mean() const noexcept { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }
    // The q-quantile (0 < q <= 1) by nearest rank: the smallest bin edge below which at
    // least ceil(q * count) samples lie. \note Real-time: no allocation (O(kBins)).
    double percentile(double q) const noexcept;
    LatencyFigures figures() const noexcept;

    // Bin layout, exposed for tests and plots.
    static std::size_t bin_index(double us) noexcept;
    static double bin_upper_edge(std::size_t i) noexcept;
    std::uint64_t bin_count(std::size_t i) const noexcept { return i < kBins ? bins_[i] : 0; }

private:
    std::vector<std::uint64_t> bins_;
    std::uint64_t count_ = 0, rejected_ = 0;
    double sum_ = 0, min_ = 0, max_ = 0;
};

}  // namespace suspd::daemon
