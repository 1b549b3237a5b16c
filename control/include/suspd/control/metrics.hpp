// Streaming metrics of Tables 2-3 and the Appendix (MODEL.md §6), constant memory.
#pragma once

#include "suspd/control/iso2631.hpp"

namespace suspd::control {

struct Metrics {
    double peak_acc = 0.0;      // m/s^2, max |zs''|
    double rms_acc = 0.0;       // m/s^2
    double rms_acc_w = 0.0;     // m/s^2, after the ISO 2631 weighting of Eq. (46)
    double peak_x1 = 0.0;       // m, max |zs|
    double peak_rsd = 0.0;      // max |zs - zu| / xR, Eq. (A.1)
    double peak_rtf = 0.0;      // max |Ft| / ((ms + mu) g), Eq. (A.2)
    double sat_frac = 0.0;      // fraction of samples with the valve saturated
    double liftoff_frac = 0.0;  // fraction of samples with the tire off the road
};

struct MetricsSample {
    double acc = 0.0;          // m/s^2
    double x1 = 0.0;           // m
    double deflection = 0.0;   // m, zs - zu
    double tire_force = 0.0;   // N, Ft (deviation from static)
    double static_load = 1.0;  // N, (ms(t) + mu) g
    bool saturated = false;
    bool liftoff = false;
};

class MetricsAccumulator {
public:
    // fs: the rate samples arrive at (Hz); xR: rattle space (m).
    MetricsAccumulator(double fs, double xR);
    void reset() noexcept;
    // \note Real-time safe. Non-finite samples are counted, not accumulated.
    void add(const MetricsSample& s) noexcept;
    Metrics result() const noexcept;
    long samples() const noexcept;
    long rejected() const noexcept;

private:
    Iso2631Filter weight_;
    double xR_;
    long n_ = 0, rejected_ = 0, n_sat_ = 0, n_lift_ = 0;
    double sum_sq_ = 0.0, sum_sq_w_ = 0.0;
    Metrics peak_{};
};

}  // namespace suspd::control
