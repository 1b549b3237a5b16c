#include "suspd/config/gains_text.hpp"

#include <charconv>
#include <cstdio>

#include "suspd/control/gain_table.hpp"

namespace suspd::config {

std::string gain_text(const control::GainField& f, double v) {
    char value[32];
    switch (f.type) {
        case control::GainType::Number: {
            // Shortest round-trip form: the recording's gain-change event is what replay
            // applies, so it must give back this exact double ("15", "0.35", "1e-05").
            const auto r = std::to_chars(value, value + sizeof value - 1, v);
            *r.ptr = '\0';
            break;
        }
        case control::GainType::Flag: std::snprintf(value, sizeof value, "%s", v != 0.0 ? "true" : "false"); break;
        case control::GainType::Choice:
            std::snprintf(value, sizeof value, "%s", f.choices[static_cast<std::size_t>(v)]);
            break;
    }
    return std::string(f.key) + '=' + value;
}

std::string gains_summary(const control::Gains& g) {
    std::string out;
    for (const control::GainField& f : control::gain_fields()) {
        if (!out.empty()) out += ' ';
        out += gain_text(f, f.get(g));
    }
    return out;
}

std::string gains_change_text(const control::Gains& from, const control::Gains& to) {
    std::string out;
    for (const control::GainField& f : control::gain_fields()) {
        if (f.get(from) == f.get(to)) continue;
        if (!out.empty()) out += ' ';
        out += gain_text(f, f.get(to));
    }
    return out.empty() ? "unchanged" : out;
}

}  // namespace suspd::config
