#include "suspd/config/gains_text.hpp"

#include <charconv>
#include <cstdio>

#include "comment_text.hpp"
#include "suspd/control/gain_table.hpp"

namespace suspd::config {

std::string number_text(double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

std::string gain_text(const control::GainField& f, double v) {
    char value[32];
    switch (f.type) {
        case control::GainType::Number:
            // The recording's gain-change event is what replay applies: the exact double.
            return std::string(f.key) + '=' + number_text(v);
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

namespace suspd::config {

std::string gains_file_text(const control::Gains& g, const std::string& comment) {
    std::string out = detail::comment_block(comment);
    // Sections (adaptive.*) are contiguous in the table: open each once.
    std::string section;
    for (const control::GainField& f : control::gain_fields()) {
        const std::string key(f.key);
        const std::size_t dot = key.find('.');
        const std::string sec = dot == std::string::npos ? "" : key.substr(0, dot);
        const std::string leaf = dot == std::string::npos ? key : key.substr(dot + 1);
        if (sec != section) {
            if (!sec.empty()) out += sec + ":\n";
            section = sec;
        }
        const std::string kv = gain_text(f, f.get(g));  // "key=value", value in round-trip form
        std::string line = (sec.empty() ? "" : "  ") + leaf + ": " + kv.substr(kv.find('=') + 1);
        if (*f.unit != '\0') line += "  # " + std::string(f.unit);
        out += line + "\n";
    }
    return out;
}

}  // namespace suspd::config
