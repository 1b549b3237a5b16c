// The closed-form roads: sine (Eq. 47), bump (Eq. 48), and the repeating wrapper.
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "suspd/sim/fast_sin.hpp"
#include "suspd/sim/road.hpp"

namespace suspd::sim {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

class SineRoad final : public Road {
public:
    explicit SineRoad(const SineRoadParams& p) : amp_(p.amplitude), w_(kTwoPi * p.freq) {}
    // Eq. (47): zr = 0.02 sin(pi t) with the defaults.
    double zr(double t) const noexcept override { return amp_ * fast_sin(w_ * t); }
    std::size_t sines(RoadSine* out, std::size_t max) const noexcept override {
        if (max >= 1) out[0] = RoadSine{amp_, w_, 0.0};
        return 1;
    }
    double base(double) const noexcept override { return 0.0; }

private:
    double amp_, w_;
};

class BumpRoad final : public Road {
public:
    explicit BumpRoad(const BumpRoadParams& p) : scale_(p.scale), rough_(p.rough) {}
    double zr(double t) const noexcept override {
        double z = base(t);
        // Eq. (48): d(t) = 0.002 sin 2 pi t + 0.002 sin 7.5 pi t, not scaled.
        if (rough_) z += kRough * fast_sin(kW1 * t) + kRough * fast_sin(kW2 * t);
        return z;
    }
    std::size_t sines(RoadSine* out, std::size_t max) const noexcept override {
        if (!rough_) return 0;
        if (max >= 1) out[0] = RoadSine{kRough, kW1, 0.0};
        if (max >= 2) out[1] = RoadSine{kRough, kW2, 0.0};
        return 2;
    }
    // The scaled polynomial of Eq. (48) alone.
    double base(double t) const noexcept override {
        // Eq. (48): a bump (3.5..6.5 s) and a dip (8.5..11.5 s) of 0.0999 m at scale 1, C1 at the joints.
        double z = 0.0;
        // Flat outside the bump and the dip (most of a run): settled by the first comparisons.
        if (!(t >= 3.5 && t < 11.5) || (t >= 6.5 && t < 8.5)) return z * scale_;
        if (t < 5.0) {
            const double s = t - 3.5;
            z = (-0.0592 * s + 0.1332) * s * s;
        } else if (t < 6.5) {
            const double s = t - 6.5;
            z = (0.0592 * s + 0.1332) * s * s;
        } else if (t < 10.0) {
            const double s = t - 8.5;
            z = (0.0592 * s - 0.1332) * s * s;
        } else {
            const double s = t - 11.5;
            z = (-0.0592 * s - 0.1332) * s * s;
        }
        return z * scale_;
    }

private:
    // Eq. (48)'s roughness d(t): amplitude (m) and the two angular frequencies (rad/s).
    static constexpr double kRough = 0.002;
    static constexpr double kW1 = kTwoPi;
    static constexpr double kW2 = 7.5 * std::numbers::pi;
    double scale_;
    bool rough_;
};

class RepeatingRoad final : public Road {
public:
    RepeatingRoad(std::unique_ptr<Road> inner, double period) : inner_(std::move(inner)), period_(period) {}
    double zr(double t) const noexcept override {
        double tm = std::fmod(t, period_);  // in (-period, period), sign of t
        if (tm < 0.0) tm += period_;
        if (tm >= period_) tm = 0.0;  // -tiny + period rounds to period
        return inner_->zr(tm);
    }

private:
    std::unique_ptr<Road> inner_;
    double period_;
};

}  // namespace

std::unique_ptr<Road> make_sine_road(const SineRoadParams& p) {
    if (!std::isfinite(p.amplitude) || !std::isfinite(p.freq))
        throw std::invalid_argument("sine road: amplitude and freq must be finite");
    return std::make_unique<SineRoad>(p);
}

std::unique_ptr<Road> make_bump_road(const BumpRoadParams& p) {
    if (!std::isfinite(p.scale) || p.scale < 0.0)
        throw std::invalid_argument("bump road: scale must be finite and >= 0");
    return std::make_unique<BumpRoad>(p);
}

std::unique_ptr<Road> make_repeating_road(std::unique_ptr<Road> inner, double period) {
    if (!inner) throw std::invalid_argument("repeating road: no inner road");
    if (!std::isfinite(period) || !(period > 0.0))
        throw std::invalid_argument("repeating road: period must be finite and > 0 s");
    return std::make_unique<RepeatingRoad>(std::move(inner), period);
}

}  // namespace suspd::sim
