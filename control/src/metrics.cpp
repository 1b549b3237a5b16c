#include "suspd/control/metrics.hpp"

#include <cmath>
#include <stdexcept>

namespace suspd::control {

MetricsAccumulator::MetricsAccumulator(double fs, double xR) : weight_(fs), xR_(xR) {
    if (!std::isfinite(xR) || xR <= 0.0)
        throw std::invalid_argument("MetricsAccumulator: xR must be finite and > 0");
}

void MetricsAccumulator::reset() noexcept {
    weight_.reset();
    n_ = rejected_ = n_sat_ = n_lift_ = 0;
    sum_sq_ = sum_sq_w_ = 0.0;
    peak_ = Metrics{};
}

void MetricsAccumulator::add(const MetricsSample& s) noexcept {
    const bool finite = std::isfinite(s.acc) && std::isfinite(s.x1) &&
                        std::isfinite(s.deflection) && std::isfinite(s.tire_force) &&
                        std::isfinite(s.static_load) && s.static_load > 0.0;
    if (!finite) {
        ++rejected_;  // counted, not accumulated; the ISO filter does not see it either
        return;
    }
    ++n_;
    const double aw = weight_.step(s.acc);  // Eq. (46)
    sum_sq_ += s.acc * s.acc;
    sum_sq_w_ += aw * aw;
    peak_.peak_acc = std::fmax(peak_.peak_acc, std::fabs(s.acc));
    peak_.peak_x1 = std::fmax(peak_.peak_x1, std::fabs(s.x1));
    peak_.peak_rsd = std::fmax(peak_.peak_rsd, std::fabs(s.deflection) / xR_);            // Eq. (A.1)
    peak_.peak_rtf = std::fmax(peak_.peak_rtf, std::fabs(s.tire_force) / s.static_load);  // Eq. (A.2)
    if (s.saturated) ++n_sat_;
    if (s.liftoff) ++n_lift_;
}

Metrics MetricsAccumulator::result() const noexcept {
    Metrics m = peak_;
    if (n_ == 0) return Metrics{};
    const double n = static_cast<double>(n_);
    m.rms_acc = std::sqrt(sum_sq_ / n);
    m.rms_acc_w = std::sqrt(sum_sq_w_ / n);
    m.sat_frac = static_cast<double>(n_sat_) / n;
    m.liftoff_frac = static_cast<double>(n_lift_) / n;
    return m;
}

long MetricsAccumulator::samples() const noexcept { return n_; }
long MetricsAccumulator::rejected() const noexcept { return rejected_; }

}  // namespace suspd::control
