// Road profiles (MODEL.md §3). \note zr() is real-time safe for every road.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace suspd::sim {

// One sinusoidal term of a road: amplitude sin(omega t + phase).
struct RoadSine {
    double amplitude = 0.0;  // m
    double omega = 0.0;      // rad/s
    double phase = 0.0;      // rad
};

class Road {
public:
    virtual ~Road() = default;
    virtual double zr(double t) const noexcept = 0;  // m
    // A road that is a base profile plus a few sinusoids may say so:
    //   zr(t) = base(t) + sum_i amplitude_i sin(omega_i t + phase_i)   (to rounding),
    // so that a caller stepping through time at a fixed step (the plant) can advance the
    // sines by rotation instead of evaluating them at every RK4 node. Returns how many terms
    // there are and copies the first min(count, max) into out; 0 (the default): none, and
    // base() is all of zr(). \note Real-time safe.
    virtual std::size_t sines(RoadSine* /*out*/, std::size_t /*max*/) const noexcept { return 0; }
    // zr(t) without the sines() terms. \note Real-time safe.
    virtual double base(double t) const noexcept { return zr(t); }
};

// Eq. (47): zr = amplitude sin(2 pi freq t)
struct SineRoadParams { double amplitude = 0.02; double freq = 0.5; };
// Eq. (48), the printed polynomial times `scale`, plus the roughness d(t) if `rough`.
struct BumpRoadParams { double scale = 0.2; bool rough = true; };
// ISO 8608 random road: class 'A'..'H', vehicle speed, seed, spatial band.
// zr(t) = sum_i A_i sin(2 pi n_i speed t + phi_i) over `components` bins of [n_min, n_max]
// (log-spaced, centre the geometric mean; or uniform, centre the midpoint), with
// A_i^2/2 = integral of Gd over bin i, Gd(n) = Gd(n0) (n/n0)^-2, n0 = 0.1 cycles/m,
// Gd(n0) = 16e-6 * 4^(class - 'A') m^3 (the geometric means of ISO 8608's classes), and the
// phases phi_i uniform in [0, 2 pi) from Rng(seed). The variance is therefore exactly
// Gd(n0) n0^2 (1/n_min - 1/n_max), and each class up doubles every value. One zr() costs
// `components` fast_sin calls (~1.5 us for 200); past ~1.5 h at 10 m/s the phases leave
// fast_sin's range and std::sin takes over (slower, same values to 1 ulp).
struct Iso8608RoadParams {
    char road_class = 'A';
    double speed = 10.0;        // m/s
    std::uint64_t seed = 1;
    double n_min = 0.011;       // cycles/m
    double n_max = 2.83;        // cycles/m
    int components = 200;       // sum of sinusoids
    // > 0: tabulate the road over [0, table_duration] s at construction and interpolate
    // (cubic Hermite on exact values and slopes), so zr() costs a few ns instead of a
    // sum of `components` sines; beyond the table it falls back to the sum.
    double table_duration = 0.0;
    bool log_spaced = true;     // false: uniform bins
};

// The factories validate their parameters (std::invalid_argument on nonsense: a negative
// scale, an unknown class, n_max <= n_min, speed <= 0, components < 1, a period <= 0,
// sampled vectors empty, of different sizes, non-finite, or t not strictly increasing).
std::unique_ptr<Road> make_sine_road(const SineRoadParams& p);
std::unique_ptr<Road> make_bump_road(const BumpRoadParams& p);
std::unique_ptr<Road> make_iso8608_road(const Iso8608RoadParams& p);
// A sampled road (t, zr), linearly interpolated, held at its ends.
std::unique_ptr<Road> make_sampled_road(std::vector<double> t, std::vector<double> zr);
// Reads "t,zr" rows (a header line allowed, '#' comments). Throws std::runtime_error
// "FILE:LINE: ..." on a malformed row, non-monotonic time, or an empty file.
// Details: '#' starts a comment anywhere on a line; blank lines are skipped; the first
// content line is a header if none of its fields is a number; a row is exactly two finite
// numbers separated by a comma (spaces allowed); t must increase strictly. An empty file
// reports its last line (0 if it has none); a file that cannot be opened gives "FILE: ...".
std::unique_ptr<Road> load_csv_road(const std::string& path);
// Repeats `inner` with the given period (for a daemon running longer than the scenario):
// zr(t) = inner(t mod period), t mod period in [0, period).
std::unique_ptr<Road> make_repeating_road(std::unique_ptr<Road> inner, double period);

}  // namespace suspd::sim
