#include "suspd/recording/header_json.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <vector>

#include "suspd/control/gain_table.hpp"

namespace suspd::daemon {

nlohmann::json gains_json(const control::Gains& g) {
    nlohmann::json j = nlohmann::json::object();
    for (const control::GainField& f : control::gain_fields()) {
        const double v = f.get(g);
        nlohmann::json value;
        switch (f.type) {
            case control::GainType::Number: value = v; break;
            case control::GainType::Flag: value = v != 0.0; break;
            case control::GainType::Choice: value = f.choices[static_cast<int>(v)]; break;
        }
        // "adaptive.kappa" nests as {"adaptive": {"kappa": …}}, as in the gains file.
        std::string pointer = std::string("/") + f.key;
        std::replace(pointer.begin(), pointer.end(), '.', '/');
        j[nlohmann::json::json_pointer(pointer)] = value;
    }
    return j;
}

std::string iso_utc_now() {
    timespec ts{};
    ::clock_gettime(CLOCK_REALTIME, &ts);
    std::tm tm{};
    ::gmtime_r(&ts.tv_sec, &tm);
    char buf[40];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
    char out[48];
    std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>(ts.tv_nsec / 1'000'000));
    return out;
}

namespace {
const char* signal_name(drivers::AiSlots::Signal s) {
    switch (s) {
        case drivers::AiSlots::Signal::Chassis: return "chassis";
        case drivers::AiSlots::Signal::Wheel: return "wheel";
        case drivers::AiSlots::Signal::Road: return "road";
        case drivers::AiSlots::Signal::Accel: return "accel";
    }
    return "unknown";
}
}  // namespace

nlohmann::json ai_slots_json(const drivers::AiSlots& slots) {
    nlohmann::json a = nlohmann::json::array();
    for (int i = 0; i < slots.count && i < static_cast<int>(slots.signal.size()); ++i) {
        const auto k = static_cast<std::size_t>(i);
        const drivers::Poly& p = slots.to_volts[k];
        std::vector<double> c(p.c.begin(), p.c.begin() + std::clamp(p.order, 0, 3) + 1);
        a.push_back({{"slot", i},
                     {"signal", signal_name(slots.signal[k])},
                     {"to_volts", {{"origin", p.origin}, {"order", p.order}, {"coefficients", c}}}});
    }
    return {{"maxdata", slots.maxdata}, {"ai", std::move(a)}};
}

}  // namespace suspd::daemon
