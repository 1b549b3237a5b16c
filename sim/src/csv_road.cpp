// A road read from a "t,zr" CSV file, e.g. the road encoder of a recorded bench run.
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "suspd/sim/road.hpp"

namespace suspd::sim {
namespace {

std::string_view trim(std::string_view s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string_view::npos) return {};
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

// The whole field as one number, or nothing.
std::optional<double> number(std::string_view field) {
    field = trim(field);
    if (field.empty()) return std::nullopt;
    if (field.front() == '+') field.remove_prefix(1);  // from_chars takes no '+'
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
    if (ec != std::errc() || ptr != field.data() + field.size()) return std::nullopt;
    return v;
}

[[noreturn]] void fail(const std::string& path, std::size_t line, const std::string& what) {
    throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
}

}  // namespace

std::unique_ptr<Road> load_csv_road(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open the road file");
    std::vector<double> t, z;
    std::string raw;
    std::size_t line = 0;
    bool content_seen = false;
    while (std::getline(in, raw)) {
        ++line;
        std::string_view s(raw);
        if (const auto hash = s.find('#'); hash != std::string_view::npos) s = s.substr(0, hash);
        s = trim(s);
        if (s.empty()) continue;
        const bool first = !content_seen;
        content_seen = true;
        const auto comma = s.find(',');
        const std::string_view f0 = comma == std::string_view::npos ? s : s.substr(0, comma);
        const std::string_view f1 = comma == std::string_view::npos ? std::string_view{} : s.substr(comma + 1);
        const auto a = number(f0);
        const auto b = comma == std::string_view::npos ? std::nullopt : number(f1);
        if (first && !a && !b) continue;  // a header such as "t,zr"
        if (!a || !b || f1.find(',') != std::string_view::npos)
            fail(path, line, "expected a row 't,zr' of two numbers, got '" + std::string(s) + "'");
        if (!std::isfinite(*a) || !std::isfinite(*b)) fail(path, line, "t and zr must be finite");
        if (!t.empty() && !(*a > t.back()))
            fail(path, line, "time " + std::string(trim(f0)) + " s does not increase (previous row: " +
                                 std::to_string(t.back()) + " s)");
        t.push_back(*a);
        z.push_back(*b);
    }
    if (t.empty()) fail(path, line, "no data rows (expected 't,zr' rows)");
    return make_sampled_road(std::move(t), std::move(z));
}

}  // namespace suspd::sim
