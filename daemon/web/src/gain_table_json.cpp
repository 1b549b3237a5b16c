#include "suspd/web/gain_table_json.hpp"

#include <cmath>

#include "suspd/control/gain_table.hpp"

namespace suspd::web {

nlohmann::json gain_table_json() {
    using nlohmann::json;
    json out = json::array();
    for (const control::GainField& f : control::gain_fields()) {
        const char* type = f.type == control::GainType::Number ? "number"
                           : f.type == control::GainType::Flag ? "flag"
                                                               : "choice";
        json choices = json::array();
        if (f.type == control::GainType::Choice)
            for (std::size_t i = 0; i < control::choice_count(f); ++i) choices.push_back(f.choices[i]);
        const auto bound = [](double v) { return std::isfinite(v) && std::abs(v) < 1e299 ? json(v) : json(nullptr); };
        const bool number = f.type == control::GainType::Number;
        out.push_back({{"key", f.key},
                       {"type", type},
                       {"unit", f.unit ? f.unit : ""},
                       {"lo", number ? bound(f.lo) : json(nullptr)},
                       {"hi", number ? bound(f.hi) : json(nullptr)},
                       {"lo_open", f.lo_open},
                       {"hi_open", f.hi_open},
                       {"help", f.help ? f.help : ""},
                       {"choices", choices}});
    }
    return out;
}

}  // namespace suspd::web
