// Road profiles (MODEL.md §3). \note zr() is real-time safe for every road.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace suspd::sim {

class Road {
public:
    virtual ~Road() = default;
    virtual double zr(double t) const noexcept = 0;  // m
};

// Eq. (47): zr = amplitude sin(2 pi freq t)
struct SineRoadParams { double amplitude = 0.02; double freq = 0.5; };
// Eq. (48), the printed polynomial times `scale`, plus the roughness d(t) if `rough`.
struct BumpRoadParams { double scale = 0.2; bool rough = true; };
// ISO 8608 random road: class 'A'..'H', vehicle speed, seed, spatial band.
struct Iso8608RoadParams {
    char road_class = 'A';
    double speed = 10.0;        // m/s
    std::uint64_t seed = 1;
    double n_min = 0.011;       // cycles/m
    double n_max = 2.83;        // cycles/m
    int components = 200;       // sum of sinusoids
};

std::unique_ptr<Road> make_sine_road(const SineRoadParams& p);
std::unique_ptr<Road> make_bump_road(const BumpRoadParams& p);
std::unique_ptr<Road> make_iso8608_road(const Iso8608RoadParams& p);
// A sampled road (t, zr), linearly interpolated, held at its ends.
std::unique_ptr<Road> make_sampled_road(std::vector<double> t, std::vector<double> zr);
// Reads "t,zr" rows (a header line allowed, '#' comments). Throws std::runtime_error
// "FILE:LINE: ..." on a malformed row, non-monotonic time, or an empty file.
std::unique_ptr<Road> load_csv_road(const std::string& path);
// Repeats `inner` with the given period (for a daemon running longer than the scenario).
std::unique_ptr<Road> make_repeating_road(std::unique_ptr<Road> inner, double period);

}  // namespace suspd::sim
