// Fixed-bin latency histogram in microseconds.
//
// Bins: 0.1 us wide on [0, 1 ms) (10 000 bins), 100 us wide on [1 ms, 100 ms) (990 bins),
// then one overflow bin. min, max, mean are exact; percentiles come from the bins and
// are reported as the upper edge of the bin holding the rank (so they err high by less
// than one bin width, never low), clamped to the exact [min, max].
//
// One thread adds (the loop); any other thread may read at any time: every counter is an
// atomic written with relaxed stores by its one writer, so a reader computes percentiles
// on its own time and the loop never scans the bins. A reader may see a sample in `count`
// a moment before it sees it in its bin; the figures are for status, that is enough.
#pragma once
#include <cstddef>
#include <atomic>
#include <cstdint>
#include <memory>

namespace suspd::daemon {

// The figures a status report or bench summary prints (JSON: service/status_json.hpp).
struct LatencyFigures {
    std::uint64_t count = 0;
    double min_us = 0, mean_us = 0, p99_us = 0, p999_us = 0, max_us = 0;  // all 0 when count == 0
};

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
    LatencyHistogram(const LatencyHistogram&) = delete;
    LatencyHistogram& operator=(const LatencyHistogram&) = delete;

    // Adds one sample. Negative values (a wake before the deadline) count in bin 0 but keep
    // their exact value in min/mean; non-finite values are refused and counted in rejected().
    // \note Real-time: O(1), no allocation, no lock.
    void add(double us) noexcept;
    // Adds other's samples (the writer's thread only). \note No allocation (O(kBins)).
    void merge(const LatencyHistogram& other) noexcept;
    // The writer's thread only. \note No allocation (O(kBins)).
    void reset() noexcept;

    std::uint64_t count() const noexcept { return get(count_); }
    std::uint64_t rejected() const noexcept { return get(rejected_); }
    std::uint64_t overflow() const noexcept { return get(bins_[kBins - 1]); }
    double min() const noexcept { return count() ? get(min_) : 0.0; }
    double max() const noexcept { return count() ? get(max_) : 0.0; }
    double mean() const noexcept;
    // The q-quantile (0 < q <= 1) by nearest rank: the smallest bin edge below which at
    // least ceil(q * count) samples lie. O(kBins): call it off the loop.
    double percentile(double q) const noexcept;
    LatencyFigures figures() const noexcept;  // O(kBins): off the loop

    // Bin layout, exposed for tests and plots.
    static std::size_t bin_index(double us) noexcept;
    static double bin_upper_edge(std::size_t i) noexcept;
    std::uint64_t bin_count(std::size_t i) const noexcept { return i < kBins ? get(bins_[i]) : 0; }

private:
    template <class T>
    static T get(const std::atomic<T>& a) noexcept { return a.load(std::memory_order_relaxed); }
    template <class T>
    static void put(std::atomic<T>& a, T v) noexcept { a.store(v, std::memory_order_relaxed); }

    std::unique_ptr<std::atomic<std::uint64_t>[]> bins_;
    std::atomic<std::uint64_t> count_{0}, rejected_{0};
    std::atomic<double> sum_{0}, min_{0}, max_{0};
};

}  // namespace suspd::daemon
