// Road profiles (MODEL.md §3): Eqs. (47), (48), ISO 8608, sampled and CSV roads.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "suspd/sim/fast_sin.hpp"
#include "suspd/sim/road.hpp"

using namespace suspd::sim;

namespace {

const std::string kData = std::string(SUSPD_SOURCE_DIR) + "/tests/sim/data/";

// RMS of zr over [0, T] sampled every dt.
double rms(const Road& r, double T, double dt) {
    double s = 0.0;
    const auto n = static_cast<long>(T / dt);
    for (long i = 0; i < n; ++i) {
        const double z = r.zr(static_cast<double>(i) * dt);
        s += z * z;
    }
    return std::sqrt(s / static_cast<double>(n));
}

std::string load_error(const std::string& file) {
    try {
        load_csv_road(kData + file);
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "(no exception)";
}

}  // namespace

TEST_CASE("road: fast_sin agrees with std::sin", "[sim][road]") {
    double worst = 0.0;
    for (int i = -500000; i <= 500000; ++i) {
        const double x = i * 1.9073486328125e-6 * 1000.0 + 0.123;  // |x| up to ~954, irregular
        worst = std::max(worst, std::fabs(fast_sin(x) - std::sin(x)));
    }
    for (int k = -1000; k <= 1000; ++k) {  // at and near the quadrant boundaries k pi/2
        for (double dx : {0.0, 1e-12, -1e-7, 0.785398, -0.785398}) {
            const double x = k * (std::numbers::pi / 2.0) + dx;
            worst = std::max(worst, std::fabs(fast_sin(x) - std::sin(x)));
        }
    }
    CHECK(worst <= 3e-16);
    CHECK(fast_sin(3.0e6) == std::sin(3.0e6));  // beyond 2^20: std::sin itself
    CHECK(std::isnan(fast_sin(std::numeric_limits<double>::quiet_NaN())));
}

TEST_CASE("road: sine, Eq. (47)", "[sim][road]") {
    const auto r = make_sine_road({});  // 0.02 sin(pi t)
    CHECK(r->zr(0.0) == 0.0);
    CHECK(r->zr(0.5) == Approx(0.02).epsilon(1e-15));
    CHECK(r->zr(1.5) == Approx(-0.02).epsilon(1e-15));
    CHECK(r->zr(1.0) == Approx(0.0).margin(1e-17));
}

TEST_CASE("road: bump, Eq. (48)", "[sim][road]") {
    SECTION("scale 0.2 without roughness: peak 0.02 m at t = 5, dip at t = 10, 0 outside") {
        const auto r = make_bump_road({0.2, false});
        // 0.2 (-0.0592 * 1.5^3 + 0.1332 * 1.5^2) = 0.2 (-0.1998 + 0.2997) = 0.2 * 0.0999 = 0.01998 m.
        CHECK(r->zr(5.0) == Approx(0.01998).epsilon(1e-12));
        CHECK(r->zr(5.0) == Approx(0.02).margin(5e-5));
        CHECK(r->zr(10.0) == Approx(-0.01998).epsilon(1e-12));
        // The pieces meet with zero slope at 5 and 10: the peak is the joint.
        CHECK(r->zr(5.0 - 1e-9) == Approx(0.01998).epsilon(1e-9));
        double peak = 0.0;
        for (int i = 0; i <= 150000; ++i) peak = std::max(peak, std::fabs(r->zr(i * 1e-4)));
        CHECK(peak == Approx(0.01998).epsilon(1e-12));
        for (double t : {0.0, 2.0, 3.5, 6.5, 7.0, 8.5, 11.5, 12.0, 15.0}) CHECK(r->zr(t) == Approx(0.0).margin(1e-15));
        // Halfway up the first piece, s = 0.75: 0.2 (-0.0592 * 0.421875 + 0.1332 * 0.5625) = 0.009990.
        CHECK(r->zr(4.25) == Approx(0.2 * (-0.0592 * 0.421875 + 0.1332 * 0.5625)).epsilon(1e-13));
    }
    SECTION("scale 1 is the printed 0.1 m bump") {
        CHECK(make_bump_road({1.0, false})->zr(5.0) == Approx(0.0999).epsilon(1e-12));
    }
    SECTION("roughness d(t) = 0.002 sin 2 pi t + 0.002 sin 7.5 pi t, not scaled") {
        const auto r = make_bump_road({0.2, true});
        // t = 0.25: 0.002 sin(pi/2) + 0.002 sin(1.875 pi) = 0.002 (1 - sin(pi/8)) = 0.0012346.
        CHECK(r->zr(0.25) == Approx(0.002 * (1.0 - std::sin(std::numbers::pi / 8.0))).epsilon(1e-13));
        // t = 5: 0.01998 + 0.002 sin(10 pi) + 0.002 sin(37.5 pi) = 0.01998 - 0.002 = 0.01798.
        CHECK(r->zr(5.0) == Approx(0.01798).epsilon(1e-12));
    }
    CHECK_THROWS_AS(make_bump_road({-1.0, false}), std::invalid_argument);
}

TEST_CASE("road: ISO 8608 classes and seeds and spectrum", "[sim][road]") {
    Iso8608RoadParams pa;  // class A, 10 m/s, 200 log-spaced bins over 0.011..2.83 cycles/m
    Iso8608RoadParams pb = pa, pc = pa;
    pb.road_class = 'B';
    pc.road_class = 'C';
    const auto a = make_iso8608_road(pa), b = make_iso8608_road(pb), c = make_iso8608_road(pc);
    // Gd(n0) is 4x per class and the phases come from the same seed, so every value doubles:
    // the RMS doubles per class.
    for (double t : {0.0, 0.37, 12.5, 99.9}) {
        CHECK(b->zr(t) == Approx(2.0 * a->zr(t)).epsilon(1e-14));
        CHECK(c->zr(t) == Approx(4.0 * a->zr(t)).epsilon(1e-14));
    }
    // Sampled at 20 Hz (below the 28 Hz top component: aliasing does not bias a mean square).
    const double ra = rms(*a, 1000.0, 0.05), rb = rms(*b, 1000.0, 0.05);
    CHECK(rb / ra == Approx(2.0).epsilon(1e-12));
    // Variance = integral of Gd over the band = Gd(n0) n0^2 (1/n_min - 1/n_max)
    //          = 16e-6 * 0.01 * (1/0.011 - 1/2.83) = 1.6e-7 * 90.556 = 1.4489e-5 m^2: RMS 3.806 mm.
    // A 1000 s window leaves the slowest components (0.11 Hz) slightly unaveraged (~0.5 % seen
    // over seeds 1..5): 2 %.
    const double expected = std::sqrt(16e-6 * 0.01 * (1.0 / 0.011 - 1.0 / 2.83));
    CHECK(expected == Approx(3.806e-3).epsilon(1e-3));
    CHECK(ra == Approx(expected).epsilon(0.02));
    Iso8608RoadParams pu = pa;
    pu.log_spaced = false;
    pu.components = 400;
    CHECK(rms(*make_iso8608_road(pu), 1000.0, 0.05) == Approx(expected).epsilon(0.02));

    // Same seed: the same values; another seed: other values.
    const auto a2 = make_iso8608_road(pa);
    Iso8608RoadParams ps = pa;
    ps.seed = 2;
    const auto s2 = make_iso8608_road(ps);
    int differ = 0;
    for (int i = 0; i < 100; ++i) {
        const double t = 0.1 * i + 0.05;
        CHECK(a2->zr(t) == a->zr(t));
        differ += s2->zr(t) != a->zr(t);
    }
    CHECK(differ == 100);

    Iso8608RoadParams bad = pa;
    bad.road_class = 'J';
    CHECK_THROWS_AS(make_iso8608_road(bad), std::invalid_argument);
    bad = pa;
    bad.n_max = bad.n_min;
    CHECK_THROWS_AS(make_iso8608_road(bad), std::invalid_argument);
    bad = pa;
    bad.speed = 0.0;
    CHECK_THROWS_AS(make_iso8608_road(bad), std::invalid_argument);
}

TEST_CASE("road: sampled road interpolates and holds its ends", "[sim][road]") {
    const auto r = make_sampled_road({0.0, 1.0, 3.0}, {0.0, 2.0, -2.0});
    CHECK(r->zr(-1.0) == 0.0);
    CHECK(r->zr(0.0) == 0.0);
    CHECK(r->zr(0.5) == Approx(1.0).epsilon(1e-15));
    CHECK(r->zr(1.0) == 2.0);
    CHECK(r->zr(2.0) == Approx(0.0).margin(1e-15));
    CHECK(r->zr(2.5) == Approx(-1.0).epsilon(1e-15));
    CHECK(r->zr(3.0) == -2.0);
    CHECK(r->zr(1e9) == -2.0);
    CHECK_THROWS_AS(make_sampled_road({}, {}), std::invalid_argument);
    CHECK_THROWS_AS(make_sampled_road({0.0, 1.0}, {0.0}), std::invalid_argument);
    CHECK_THROWS_AS(make_sampled_road({0.0, 0.0}, {0.0, 1.0}), std::invalid_argument);
}

TEST_CASE("road: CSV file", "[sim][road]") {
    SECTION("header, comments and blank lines; linear interpolation") {
        const auto r = load_csv_road(kData + "road_header.csv");
        CHECK(r->zr(0.25) == Approx(0.005).epsilon(1e-14));  // halfway between (0, 0) and (0.5, 0.01)
        CHECK(r->zr(0.75) == Approx(0.02).epsilon(1e-14));   // halfway between 0.01 and 0.03
        CHECK(r->zr(2.0) == 0.03);                           // held after the last row
    }
    SECTION("errors name the file and the line") {
        const std::string bad = load_error("road_bad_row.csv");
        CHECK_THAT(bad, Catch::Matchers::Contains("road_bad_row.csv:4:"));
        CHECK_THAT(bad, Catch::Matchers::Contains("0.2,abc"));
        CHECK_THAT(load_error("road_not_increasing.csv"), Catch::Matchers::Contains("road_not_increasing.csv:3:"));
        CHECK_THAT(load_error("road_not_increasing.csv"), Catch::Matchers::Contains("does not increase"));
        CHECK_THAT(load_error("road_three_fields.csv"), Catch::Matchers::Contains("road_three_fields.csv:2:"));
        CHECK_THAT(load_error("road_empty.csv"), Catch::Matchers::Contains("road_empty.csv:2: no data rows"));
        CHECK_THAT(load_error("road_header_only.csv"), Catch::Matchers::Contains("road_header_only.csv:1: no data rows"));
        CHECK_THAT(load_error("no_such_file.csv"), Catch::Matchers::Contains("no_such_file.csv: cannot open"));
    }
}

TEST_CASE("road: repeating road", "[sim][road]") {
    const auto r = make_repeating_road(make_sampled_road({0.0, 1.0}, {0.0, 1.0}), 2.0);
    CHECK(r->zr(0.5) == Approx(0.5).epsilon(1e-15));
    CHECK(r->zr(2.5) == Approx(0.5).epsilon(1e-15));
    CHECK(r->zr(41.25) == Approx(1.0).epsilon(1e-15));  // 41.25 mod 2 = 1.25: held at 1
    CHECK(r->zr(-1.5) == Approx(0.5).epsilon(1e-15));   // -1.5 mod 2 = 0.5
    CHECK_THROWS_AS(make_repeating_road(make_sine_road({}), 0.0), std::invalid_argument);
}

TEST_CASE("road: a tabulated ISO 8608 road equals the sum of its sines", "[sim][road]") {
    // Hermite interpolation on exact values and slopes at 64 knots per fastest period:
    // error ~ (w h)^4 / 384 of that component's amplitude, far below a micrometre.
    Iso8608RoadParams p;
    p.road_class = 'C';
    p.speed = 10.0;
    const auto direct = make_iso8608_road(p);
    p.table_duration = 5.0;
    const auto table = make_iso8608_road(p);
    double worst = 0.0;
    for (int k = 0; k < 50000; ++k) {
        const double t = 1.0e-4 * k + 3.3e-6;  // between knots
        worst = std::max(worst, std::fabs(table->zr(t) - direct->zr(t)));
    }
    CHECK(worst < 1.0e-7);
    // beyond the table it falls back to the sum itself
    CHECK(table->zr(7.25) == direct->zr(7.25));
}
