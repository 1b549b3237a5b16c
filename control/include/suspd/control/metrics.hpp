// Streaming metrics of Tables 2-3 and the Appendix (MODEL.md §6), constant memory.
#pragma once

#include "suspd/control/iso2631.hpp"

namespace suspd::control {

// Which frequency weighting rms_acc_w, crest_factor, mtvv and vdv use (`metrics.weighting`).
enum class Weighting : unsigned char {
    PaperEq46,  // "paper-eq46": the paper's 4th-order approximation, Eq. (46)
    Iso2631Wk,  // "iso2631-wk": ISO 2631-1:1997 Annex A, Wk (vertical, seated)
    Iso2631Wd,  // "iso2631-wd": ISO 2631-1:1997 Annex A, Wd (horizontal)
};
const char* to_string(Weighting w) noexcept;
bool parse_weighting(const char* s, Weighting& out) noexcept;

struct Metrics {
    double peak_acc = 0.0;      // m/s^2, max |zs''|
    double rms_acc = 0.0;       // m/s^2
    double rms_acc_w = 0.0;     // m/s^2, after the ISO 2631 weighting of Eq. (46)
    double peak_x1 = 0.0;       // m, max |zs|
    double peak_rsd = 0.0;      // max |zs - zu| / xR, Eq. (A.1)
    double peak_rtf = 0.0;      // max |Ft| / ((ms + mu) g), Eq. (A.2)
    double sat_frac = 0.0;      // fraction of samples with the valve saturated
    double liftoff_frac = 0.0;  // fraction of samples with the tire off the road
    double crest_factor = 0.0;  // max |aw| / rms(aw), ISO 2631-1 6.2.1 (weighted)
    double mtvv = 0.0;          // m/s^2, max of the 1 s running RMS of aw, ISO 2631-1 Eq. (4)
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
    // fs: the rate samples arrive at (Hz); xR: rattle space (m).
    MetricsAccumulator(double fs, double xR, Weighting w = Weighting::PaperEq46);
    Weighting weighting() const noexcept;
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
