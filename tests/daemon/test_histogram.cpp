// LatencyHistogram: bin layout, exact min/mean/max, percentiles from bins, merge.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "suspd/service/status_json.hpp"

#include "no_alloc.hpp"
#include "suspd/realtime/histogram.hpp"

using suspd::daemon::LatencyFigures;
using suspd::daemon::LatencyHistogram;

TEST_CASE("histogram bins: 0.1 us to 1 ms, 100 us to 100 ms, then overflow", "[histogram]") {
    CHECK(LatencyHistogram::kBins == 10000 + 990 + 1);
    CHECK(LatencyHistogram::bin_index(0.0) == 0);
    CHECK(LatencyHistogram::bin_index(-5.0) == 0);
    CHECK(LatencyHistogram::bin_index(0.05) == 0);
    CHECK(LatencyHistogram::bin_index(0.1) == 1);
    CHECK(LatencyHistogram::bin_index(990.0) == 9900);  // 990 * 10, exactly
    CHECK(LatencyHistogram::bin_index(999.95) == 9999);
    CHECK(LatencyHistogram::bin_index(1000.0) == 10000);        // first coarse bin [1000, 1100)
    CHECK(LatencyHistogram::bin_index(1550.0) == 10005);        // (1550 - 1000) / 100 = 5
    CHECK(LatencyHistogram::bin_index(99999.0) == 10989);       // last coarse bin [99900, 100000)
    CHECK(LatencyHistogram::bin_index(100000.0) == 10990);      // overflow
    CHECK(LatencyHistogram::bin_upper_edge(9900) == Approx(990.1));
    CHECK(LatencyHistogram::bin_upper_edge(10005) == 1600.0);
    CHECK(std::isinf(LatencyHistogram::bin_upper_edge(10990)));
}

TEST_CASE("histogram of 1..1000 us uniform: exact min/mean/max, p99 = 990 within a bin", "[histogram]") {
    LatencyHistogram h;
    for (int i = 1; i <= 1000; ++i) h.add(i);
    const LatencyFigures f = h.figures();
    REQUIRE(f.count == 1000);
    REQUIRE(f.min_us == 1.0);
    REQUIRE(f.max_us == 1000.0);
    REQUIRE(f.mean_us == 500.5);  // (1 + 1000) / 2; the sum 500500 is exact in a double
    // Nearest rank: p99 is the 990th smallest = 990 us, in bin [990.0, 990.1); reported as
    // that bin's upper edge, so within one 0.1 us bin above the true value.
    REQUIRE(f.p99_us >= 990.0);
    REQUIRE(f.p99_us == Approx(990.1).margin(1e-9));
    // p99.9: the 999th smallest = 999 us -> 999.1.
    REQUIRE(f.p999_us == Approx(999.1).margin(1e-9));
    REQUIRE(h.percentile(0.5) == Approx(500.1).margin(1e-9));  // 500th smallest = 500
    REQUIRE(h.percentile(1.0) == 1000.0);                      // the exact max
}

TEST_CASE("histogram coarse and overflow bins, clamped to the exact extremes", "[histogram]") {
    LatencyHistogram h;
    h.add(1500.0);    // coarse bin [1500, 1600)
    h.add(2500.0);    // coarse bin [2500, 2600)
    h.add(250000.0);  // beyond 100 ms: overflow
    REQUIRE(h.overflow() == 1);
    REQUIRE(h.bin_count(10005) == 1);
    REQUIRE(h.percentile(1.0 / 3.0) == 1600.0);       // rank 1: first bin's upper edge
    REQUIRE(h.percentile(2.0 / 3.0) == 2600.0);       // rank 2
    REQUIRE(h.percentile(0.99) == 250000.0);          // rank 3 in overflow: its edge is +inf, clamped to max
    REQUIRE(h.min() == 1500.0);

    LatencyHistogram one;
    one.add(3.0);
    REQUIRE(one.percentile(0.99) == 3.0);  // bin edge 3.1 clamped to the exact max 3.0
}

TEST_CASE("histogram refuses non-finite samples and keeps negative ones exact", "[histogram]") {
    LatencyHistogram h;
    h.add(std::numeric_limits<double>::quiet_NaN());
    h.add(std::numeric_limits<double>::infinity());
    REQUIRE(h.count() == 0);
    REQUIRE(h.rejected() == 2);
    REQUIRE(h.figures().max_us == 0.0);  // empty: all figures 0
    h.add(-3.0);
    h.add(5.0);
    REQUIRE(h.min() == -3.0);
    REQUIRE(h.mean() == 1.0);  // (-3 + 5) / 2
    REQUIRE(h.bin_count(0) == 1);
}

TEST_CASE("histogram merge equals adding everything to one", "[histogram]") {
    LatencyHistogram a, b, all;
    for (int i = 1; i <= 500; ++i) {
        a.add(i);
        all.add(i);
    }
    for (int i = 501; i <= 1000; ++i) {
        b.add(i);
        all.add(i);
    }
    a.merge(b);
    const LatencyFigures m = a.figures(), w = all.figures();
    REQUIRE(m.count == w.count);
    REQUIRE(m.min_us == w.min_us);
    REQUIRE(m.max_us == w.max_us);
    REQUIRE(m.mean_us == w.mean_us);  // 125250 + 375250 = 500500, exact
    REQUIRE(m.p99_us == w.p99_us);
    REQUIRE(m.p999_us == w.p999_us);
    LatencyHistogram empty;
    empty.merge(b);
    REQUIRE(empty.min() == 501.0);
    a.reset();
    REQUIRE(a.count() == 0);
    REQUIRE(a.bin_count(9900) == 0);
}

TEST_CASE("histogram figures convert to JSON", "[histogram]") {
    LatencyHistogram h;
    h.add(2.0);
    h.add(4.0);
    const nlohmann::json j = h.figures();
    REQUIRE(j.at("count") == 2);
    REQUIRE(j.at("min_us") == 2.0);
    REQUIRE(j.at("mean_us") == 3.0);
    REQUIRE(j.at("max_us") == 4.0);
    REQUIRE(j.contains("p99_us"));
    REQUIRE(j.contains("p999_us"));
}

TEST_CASE("histogram add, merge and figures allocate nothing", "[histogram][noalloc]") {
    LatencyHistogram h, other;
    other.add(1.0);
    suspd::test::NoAllocScope guard;
    for (int i = 0; i < 100000; ++i) h.add(0.01 * (i % 5000));
    h.merge(other);
    const LatencyFigures f = h.figures();
    REQUIRE(guard.allocations() == 0);
    REQUIRE(f.count == 100001);
}
