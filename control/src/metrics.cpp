#include "suspd/control/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace suspd::control {

namespace {
// The MTVV window: round(fs * 1 s) samples, at least one.
std::size_t window_samples(double fs) {
    if (!std::isfinite(fs) || fs <= 0.0) throw std::invalid_argument("MetricsAccumulator: fs must be finite and > 0");
    const double n = std::round(fs * 1.0);
    if (n > 1e8) throw std::invalid_argument("MetricsAccumulator: fs above 1e8 Hz (the 1 s MTVV window)");
    return n < 1.0 ? 1 : static_cast<std::size_t>(n);
}
}  // namespace

MetricsAccumulator::MetricsAccumulator(double fs, double xR, Weighting w)
    : weight_(w, fs), xR_(xR), dt_(1.0 / fs), ring_(window_samples(fs), 0.0) {
    if (!std::isfinite(xR) || xR <= 0.0)
        throw std::invalid_argument("MetricsAccumulator: xR must be finite and > 0");
}

Weighting MetricsAccumulator::weighting() const noexcept { return weight_.weighting(); }

void MetricsAccumulator::reset() noexcept {
    weight_.reset();
    n_ = rejected_ = n_sat_ = n_lift_ = 0;
    sum_sq_ = sum_sq_w_ = sum_4_w_ = peak_w_ = 0.0;
    for (double& v : ring_) v = 0.0;
    head_ = 0;
    win_sum_ = fresh_ = win_max_ = 0.0;
    peak_ = Metrics{};
}

void MetricsAccumulator::add(const MetricsSample& s) noexcept {
    // x - x is 0 for a finite x and NaN otherwise: one comparison for all five.
    const double probe = ((s.acc - s.acc) + (s.x1 - s.x1)) + ((s.deflection - s.deflection) +
                         (s.tire_force - s.tire_force)) + (s.static_load - s.static_load);
    if (!(probe == 0.0 && s.static_load > 0.0)) {
        ++rejected_;  // counted, not accumulated; the ISO filter does not see it either
        return;
    }
    ++n_;
    const double aw = weight_.step(s.acc);  // Eq. (46) or Annex A Eq. (A.5)
    const double aw2 = aw * aw;
    sum_sq_ += s.acc * s.acc;
    sum_sq_w_ += aw2;
    sum_4_w_ += aw2 * aw2;  // VDV, ISO 2631-1 Eq. (6): the integral of aw^4 dt, times 1/dt
    // std::max, not std::fmax (a libm call at every plant substep): every value here is
    // finite (checked above, and a stable filter of finite input), where the two agree.
    peak_w_ = std::max(peak_w_, std::fabs(aw));

    // Running sum of aw^2 over the last round(fs) samples, ISO 2631-1 Eq. (4) (linear form).
    double* const ring = ring_.data();
    const std::size_t len = ring_.size();
    win_sum_ += aw2 - ring[head_];
    ring[head_] = aw2;
    fresh_ += aw2;
    if (++head_ == len) {
        head_ = 0;
        win_sum_ = fresh_;  // the ring holds exactly what fresh_ summed: no drift carried on
        fresh_ = 0.0;
    }
    // Only whole windows count: a partial one would be an RMS over less than 1 s.
    if (static_cast<std::size_t>(n_) >= len) win_max_ = std::max(win_max_, win_sum_);

    peak_.peak_acc = std::max(peak_.peak_acc, std::fabs(s.acc));
    peak_.peak_x1 = std::max(peak_.peak_x1, std::fabs(s.x1));
    // peak_rsd holds max |zs - zu| (m) until result() divides it by xR, Eq. (A.1): rounding
    // is monotonic, so that is bit for bit the max of the quotients, one division per run.
    peak_.peak_rsd = std::max(peak_.peak_rsd, std::fabs(s.deflection));
    peak_.peak_rtf = std::max(peak_.peak_rtf, std::fabs(s.tire_force) / s.static_load);  // Eq. (A.2)
    if (s.saturated) ++n_sat_;
    if (s.liftoff) ++n_lift_;
}

Metrics MetricsAccumulator::result() const noexcept {
    Metrics m = peak_;
    if (n_ == 0) return Metrics{};
    m.peak_rsd = peak_.peak_rsd / xR_;  // Eq. (A.1), see add()
    const double n = static_cast<double>(n_);
    m.rms_acc = std::sqrt(sum_sq_ / n);
    m.rms_acc_w = std::sqrt(sum_sq_w_ / n);
    m.sat_frac = static_cast<double>(n_sat_) / n;
    m.liftoff_frac = static_cast<double>(n_lift_) / n;
    m.crest_factor = m.rms_acc_w > 0.0 ? peak_w_ / m.rms_acc_w : 0.0;  // ISO 2631-1 6.2.1
    const auto len = static_cast<double>(ring_.size());
    if (static_cast<std::size_t>(n_) >= ring_.size())
        m.mtvv = std::sqrt(std::fmax(win_max_, 0.0) / len);  // Eq. (4): the largest 1 s RMS
    else
        m.mtvv = m.rms_acc_w;  // shorter than 1 s: the RMS over what there is
    m.vdv = std::sqrt(std::sqrt(sum_4_w_ * dt_));  // Eq. (6), m/s^1.75
    return m;
}

double MetricsAccumulator::running_rms() const noexcept {
    if (n_ == 0) return 0.0;
    const std::size_t len = std::min(static_cast<std::size_t>(n_), ring_.size());
    return std::sqrt(std::fmax(win_sum_, 0.0) / static_cast<double>(len));
}

long MetricsAccumulator::samples() const noexcept { return n_; }
long MetricsAccumulator::rejected() const noexcept { return rejected_; }

}  // namespace suspd::control
