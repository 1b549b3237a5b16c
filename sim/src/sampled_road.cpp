// A road given as samples (t, zr): linear interpolation, held at the ends.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "suspd/sim/road.hpp"

namespace suspd::sim {
namespace {

class SampledRoad final : public Road {
public:
    SampledRoad(std::vector<double> t, std::vector<double> z) : t_(std::move(t)), z_(std::move(z)) {}
    double zr(double t) const noexcept override {
        if (!(t > t_.front())) return z_.front();  // before the first sample (or NaN): held
        if (t >= t_.back()) return z_.back();
        // First sample strictly after t: t_[i-1] <= t < t_[i]. O(log n), no allocation.
        const auto it = std::upper_bound(t_.begin(), t_.end(), t);
        const auto i = static_cast<std::size_t>(it - t_.begin());
        const double t0 = t_[i - 1], t1 = t_[i];
        const double w = (t - t0) / (t1 - t0);
        return z_[i - 1] + w * (z_[i] - z_[i - 1]);
    }

private:
    std::vector<double> t_, z_;
};

}  // namespace

std::unique_ptr<Road> make_sampled_road(std::vector<double> t, std::vector<double> zr) {
    if (t.empty()) throw std::invalid_argument("sampled road: no samples");
    if (t.size() != zr.size()) throw std::invalid_argument("sampled road: t and zr differ in length");
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (!std::isfinite(t[i]) || !std::isfinite(zr[i]))
            throw std::invalid_argument("sampled road: sample " + std::to_string(i) + " is not finite");
        if (i > 0 && !(t[i] > t[i - 1]))
            throw std::invalid_argument("sampled road: t must increase strictly (sample " + std::to_string(i) + ")");
    }
    return std::make_unique<SampledRoad>(std::move(t), std::move(zr));
}

}  // namespace suspd::sim
