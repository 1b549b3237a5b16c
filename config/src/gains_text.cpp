#include "suspd/config/gains_text.hpp"

#include <cstdio>

#include "suspd/control/gain_table.hpp"

namespace suspd::config {

std::string gains_summary(const control::Gains& g) {
    std::string out;
    for (const control::GainField& f : control::gain_fields()) {
        const double v = f.get(g);
        char value[32];
        switch (f.type) {
            case control::GainType::Number: std::snprintf(value, sizeof value, "%g", v); break;
            case control::GainType::Flag: std::snprintf(value, sizeof value, "%s", v != 0.0 ? "true" : "false"); break;
            case control::GainType::Choice:
                std::snprintf(value, sizeof value, "%s", f.choices[static_cast<std::size_t>(v)]);
                break;
        }
        if (!out.empty()) out += ' ';
        out += f.key;
        out += '=';
        out += value;
    }
    return out;
}

}  // namespace suspd::config
