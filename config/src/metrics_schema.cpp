// `metrics:` of a scenario or a daemon config: which ISO 2631 weighting the comfort
// figures (rms_acc_w, crest_factor, mtvv, vdv) use.
#include "schema.hpp"

namespace suspd::config::detail {

void read_metrics(Reader& r, control::Weighting& w) {
    // The words are control's own (to_string / parse_weighting): one list for both.
    const std::string v = r.choice("weighting", control::to_string(w), control::kWeightingNames);
    if (!control::parse_weighting(v.c_str(), w)) r.fail("weighting", "'" + v + "' is not a weighting");
}

void check_weighting_rate(const Reader& r, control::Weighting w, double fs_hz, const std::string& rate_key) {
    const double min = control::min_sample_rate(w);
    if (fs_hz >= min) return;
    r.fail("weighting", std::string(control::to_string(w)) + " needs " + rate_key + " >= " +
                            std::to_string(static_cast<int>(min)) + " Hz (the metrics run at that rate), " +
                            rate_key + " is " + std::to_string(static_cast<long>(fs_hz)) +
                            " Hz; allowed at that rate: paper-eq46");
}

}  // namespace suspd::config::detail
