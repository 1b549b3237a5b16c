// ISO 8608 random road as a sum of sinusoids (MODEL.md §3).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "suspd/sim/fast_sin.hpp"
#include "suspd/sim/road.hpp"
#include "suspd/sim/sensors.hpp"

namespace suspd::sim {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kN0 = 0.1;        // cycles/m, ISO 8608 reference spatial frequency
constexpr double kGdA = 16.0e-6;   // m^3, Gd(n0) of class A (geometric mean of the class)

class Iso8608Road final : public Road {
public:
    explicit Iso8608Road(const Iso8608RoadParams& p) {
        const int k = (p.road_class >= 'a' ? p.road_class - 'a' : p.road_class - 'A');
        // 4^k exactly: a power of two, so a class up scales each amplitude by exactly 2.
        const double gd0 = kGdA * std::ldexp(1.0, 2 * k);
        const auto n = static_cast<std::size_t>(p.components);
        amp_.resize(n);
        w_.resize(n);
        phase_.resize(n);
        Rng rng(p.seed);
        const double ratio = p.n_max / p.n_min;
        const double width = (p.n_max - p.n_min) / static_cast<double>(n);
        for (std::size_t i = 0; i < n; ++i) {
            const double fi = static_cast<double>(i), fn = static_cast<double>(n);
            double lo, hi, centre;
            if (p.log_spaced) {
                lo = p.n_min * std::pow(ratio, fi / fn);
                hi = (i + 1 == n) ? p.n_max : p.n_min * std::pow(ratio, (fi + 1.0) / fn);
                centre = std::sqrt(lo * hi);
            } else {
                lo = p.n_min + fi * width;
                hi = (i + 1 == n) ? p.n_max : p.n_min + (fi + 1.0) * width;
                centre = 0.5 * (lo + hi);
            }
            // Integral over the bin of Gd(n0) (n/n0)^-2 dn = Gd(n0) n0^2 (1/lo - 1/hi);
            // a sinusoid of amplitude A carries A^2/2 of it.
            const double power = gd0 * kN0 * kN0 * (1.0 / lo - 1.0 / hi);
            amp_[i] = std::sqrt(2.0 * power);
            w_[i] = kTwoPi * centre * p.speed;  // temporal frequency = n * speed
            phase_[i] = kTwoPi * rng.uniform();
        }
        if (p.table_duration > 0.0) tabulate(p.table_duration);
    }
    double zr(double t) const noexcept override {
        if (t >= 0.0 && t < t_end_) {
            // Cubic Hermite between knots k and k+1 with the exact slopes.
            const double x = t * rate_;
            const auto k = static_cast<std::size_t>(x);
            const double u = x - static_cast<double>(k), h = 1.0 / rate_;
            const double z0 = z_[k], z1 = z_[k + 1], d0 = dz_[k] * h, d1 = dz_[k + 1] * h;
            const double u2 = u * u, u3 = u2 * u;
            return (2 * u3 - 3 * u2 + 1) * z0 + (u3 - 2 * u2 + u) * d0 + (-2 * u3 + 3 * u2) * z1 + (u3 - u2) * d1;
        }
        return sum(t);
    }

private:
    double sum(double t) const noexcept {
        double z = 0.0;
        for (std::size_t i = 0; i < amp_.size(); ++i) z += amp_[i] * fast_sin(w_[i] * t + phase_[i]);
        return z;
    }
    void tabulate(double duration) {
        // 64 knots per period of the fastest component: Hermite error ~ (w h)^4 / 384 ~ 6e-7 of it.
        double w_max = 0.0;
        for (double w : w_) w_max = std::max(w_max, w);
        rate_ = std::max(1000.0, 64.0 * w_max / kTwoPi);
        const auto n = static_cast<std::size_t>(std::ceil(duration * rate_)) + 2;
        z_.resize(n);
        dz_.resize(n);
        for (std::size_t k = 0; k < n; ++k) {
            const double t = static_cast<double>(k) / rate_;
            double z = 0.0, dz = 0.0;
            for (std::size_t i = 0; i < amp_.size(); ++i) {
                const double a = w_[i] * t + phase_[i];
                z += amp_[i] * std::sin(a);
                dz += amp_[i] * w_[i] * std::cos(a);
            }
            z_[k] = z;
            dz_[k] = dz;
        }
        t_end_ = static_cast<double>(n - 2) / rate_;
    }

    std::vector<double> amp_, w_, phase_;
    std::vector<double> z_, dz_;  // tabulated values and slopes
    double rate_ = 1.0, t_end_ = 0.0;
};

}  // namespace

std::unique_ptr<Road> make_iso8608_road(const Iso8608RoadParams& p) {
    const char c = p.road_class;
    if (!((c >= 'A' && c <= 'H') || (c >= 'a' && c <= 'h')))
        throw std::invalid_argument(std::string("iso8608 road: class must be A..H, got '") + c + "'");
    if (!std::isfinite(p.speed) || !(p.speed > 0.0))
        throw std::invalid_argument("iso8608 road: speed must be finite and > 0 m/s");
    if (!std::isfinite(p.n_min) || !std::isfinite(p.n_max) || !(p.n_min > 0.0) || !(p.n_max > p.n_min))
        throw std::invalid_argument("iso8608 road: need 0 < n_min < n_max (cycles/m)");
    if (p.components < 1) throw std::invalid_argument("iso8608 road: components must be >= 1");
    return std::make_unique<Iso8608Road>(p);
}

}  // namespace suspd::sim
