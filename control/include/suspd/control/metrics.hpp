// Streaming metrics of Tables 2-3 and the Appendix (MODEL.md §6), constant memory.
#pragma once

#include <vector>

#include "suspd/control/iso2631.hpp"

namespace suspd::control {

// Weighting, to_string(Weighting) and parse_weighting() live in iso2631.hpp with the filters.

struct Metrics {
    double peak_acc = 0.0;      // m/s^2, max |zs''|
    double rms_acc = 0.0;       // m/s^2
    double rms_acc_w = 0.0;     // m/s^2, after the chosen weighting (Eq. (46) or Annex A)
    double peak_x1 = 0.0;       // m, max |zs|
    double peak_rsd = 0.0;      // max |zs - zu| / xR, Eq. (A.1)
    double peak_rtf = 0.0;      // max |Ft| / ((ms + mu) g), Eq. (A.2)
    double sat_frac = 0.0;      // fraction of samples with the valve saturated
    double liftoff_frac = 0.0;  // fraction of samples with the tire off the road
    double crest_factor = 0.0;  // max |aw| / rms(aw), ISO 2631-1 6.2.1 (weighted)
    // m/s^2, max of the 1 s running RMS of aw, ISO 2631-1 Eq. (4) in its linear-integration
    // form (rectangular window tau = 1 s, not the exponential variant), over whole windows;
    // a run shorter than 1 s gives the RMS over what there is.
    double mtvv = 0.0;
    double vdv = 0.0;           // m/s^1.75, (integral of aw^4 dt)^(1/4), ISO 2631-1 Eq. (6)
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
    // fs: the rate samples arrive at (Hz); xR: rattle space (m). Allocates the 1 s MTVV
    // window (round(fs) samples). Throws std::invalid_argument for a bad xR or an fs the
    // weighting cannot be built at (WeightingFilter, min_sample_rate).
    // \note Not real-time safe.
    MetricsAccumulator(double fs, double xR, Weighting w = Weighting::PaperEq46);
    Weighting weighting() const noexcept;
    void reset() noexcept;
    // \note Real-time safe (no allocation). Non-finite samples are counted, not
    // accumulated; they do not enter the MTVV window either.
    void add(const MetricsSample& s) noexcept;
    Metrics result() const noexcept;
    // The running RMS of aw over the last 1 s, ISO 2631-1 Eq. (4)'s aw(t0) (over what
    // there is before the first whole second), m/s^2. \note Real-time safe.
    double running_rms() const noexcept;
    long samples() const noexcept;
    long rejected() const noexcept;

private:
    WeightingFilter weight_;
    double xR_;
    double dt_;
    long n_ = 0, rejected_ = 0, n_sat_ = 0, n_lift_ = 0;
    double sum_sq_ = 0.0, sum_sq_w_ = 0.0;
    double sum_4_w_ = 0.0;   // sum of aw^4, for the VDV
    double peak_w_ = 0.0;    // max |aw|, for the crest factor
    // MTVV: the last round(fs) values of aw^2 in a ring, their running sum, and the max of
    // that sum over whole windows. Drift guard: fresh_ sums the squares written since the
    // ring last wrapped; at each wrap those are exactly the ring's contents, so win_sum_
    // is replaced by that freshly summed value once per window, and rounding from the
    // add-new/subtract-old updates never outlives one window.
    std::vector<double> ring_;
    std::size_t head_ = 0;
    double win_sum_ = 0.0, fresh_ = 0.0, win_max_ = 0.0;
    Metrics peak_{};
};

}  // namespace suspd::control
