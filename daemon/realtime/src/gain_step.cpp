#include "suspd/realtime/gain_step.hpp"

#include "suspd/control/gain_table.hpp"

namespace suspd::daemon {

namespace {
bool within_factor(double from, double to) noexcept {
    if (from == to) return true;
    if (!(from > 0.0) || !(to > 0.0)) return false;  // to or from zero is no small step
    return to <= from * kMaxArmedGainFactor && to * kMaxArmedGainFactor >= from;
}
}  // namespace

const char* armed_gain_step(const control::Gains& from, const control::Gains& to) noexcept {
    for (const control::GainField& f : control::gain_fields()) {
        const double a = f.get(from), b = f.get(to);
        if (f.type != control::GainType::Number) {
            if (a != b) return "the switching law cannot change while ARMED: disarm first";
        } else if (!within_factor(a, b)) {
            return "while ARMED each gain may change by at most 2x per step: disarm, or go in steps";
        }
    }
    return nullptr;
}

}  // namespace suspd::daemon
