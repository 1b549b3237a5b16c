// `suspd tune`'s command-line values (tune_args.hpp): metric keys, constraints, bounds.
#include "suspd/tuning/tune_args.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

namespace suspd::tuning {

namespace {

struct MetricKey {
    const char* key;
    double control::Metrics::*field;
};
// `suspd sim`'s JSON keys, in its table's order.
constexpr MetricKey kMetrics[] = {
    {"peak_acc", &control::Metrics::peak_acc},         {"rms_acc", &control::Metrics::rms_acc},
    {"rms_acc_w", &control::Metrics::rms_acc_w},       {"peak_x1", &control::Metrics::peak_x1},
    {"peak_rsd", &control::Metrics::peak_rsd},         {"peak_rtf", &control::Metrics::peak_rtf},
    {"sat_frac", &control::Metrics::sat_frac},         {"liftoff_frac", &control::Metrics::liftoff_frac},
    {"crest_factor", &control::Metrics::crest_factor}, {"mtvv", &control::Metrics::mtvv},
    {"vdv", &control::Metrics::vdv},
};

}  // namespace

bool parse_number(std::string_view s, double& out) {
    while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
    while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
    if (s.empty()) return false;
    if (s.front() == '+') s.remove_prefix(1);
    const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
    return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(out);
}

std::string known_metrics() {
    std::string s;
    for (const auto& m : kMetrics) s += (s.empty() ? "" : ", ") + std::string(m.key);
    return s;
}

const std::vector<std::string>& metric_keys() {
    static const std::vector<std::string> keys = [] {
        std::vector<std::string> k;
        for (const auto& m : kMetrics) k.emplace_back(m.key);
        return k;
    }();
    return keys;
}

double metric_value(const control::Metrics& m, std::string_view key) {
    for (const auto& k : kMetrics)
        if (key == k.key) return m.*k.field;
    throw TuneError("unknown metric '" + std::string(key) + "'; known: " + known_metrics());
}

MetricConstraint parse_constraint(const std::string& text) {
    const auto pos = text.find_first_of("<>");
    if (pos == std::string::npos)
        throw TuneError("constraint '" + text + "': expected METRIC<VALUE, <=, > or >= (e.g. peak_rsd<0.8)");
    MetricConstraint c;
    c.text = text;
    std::string_view metric(text.data(), pos);
    if (const auto colon = metric.rfind(':'); colon != std::string_view::npos) {
        std::string_view scope = metric.substr(0, colon);
        while (!scope.empty() && scope.back() == ' ') scope.remove_suffix(1);
        while (!scope.empty() && scope.front() == ' ') scope.remove_prefix(1);
        if (scope.empty()) throw TuneError("constraint '" + text + "': no scenario before ':'");
        c.scenario = std::string(scope);
        metric.remove_prefix(colon + 1);
    }
    while (!metric.empty() && metric.back() == ' ') metric.remove_suffix(1);
    while (!metric.empty() && metric.front() == ' ') metric.remove_prefix(1);
    c.metric = std::string(metric);
    std::size_t at = pos + 1;
    const bool eq = at < text.size() && text[at] == '=';
    if (eq) ++at;
    c.op = text[pos] == '<' ? (eq ? CompareOp::LessEqual : CompareOp::Less)
                            : (eq ? CompareOp::GreaterEqual : CompareOp::Greater);
    std::string_view value(text.data() + at, text.size() - at);
    while (!value.empty() && value.front() == ' ') value.remove_prefix(1);
    while (!value.empty() && value.back() == ' ') value.remove_suffix(1);
    if (c.metric.empty()) throw TuneError("constraint '" + text + "': no metric before the comparison");
    bool known = false;
    for (const auto& k : kMetrics) known = known || c.metric == k.key;
    if (!known) throw TuneError("constraint '" + text + "': unknown metric '" + c.metric + "'; known: " + known_metrics());
    if (value == "paper") {
        c.vs_paper = true;
    } else if (!parse_number(value, c.value)) {
        throw TuneError("constraint '" + text + "': '" + std::string(value) +
                        "' is not a number (or `paper`: the paper gains' value on each case)");
    }
    return c;
}

bool constraint_met(const MetricConstraint& c, double value, double paper) noexcept {
    const double b = c.vs_paper ? paper : c.value;
    switch (c.op) {
        case CompareOp::Less: return value < b;
        case CompareOp::LessEqual: return value <= b;
        case CompareOp::Greater: return value > b;
        case CompareOp::GreaterEqual: return value >= b;
    }
    return false;
}

double constraint_margin(const MetricConstraint& c, double value, double paper) noexcept {
    const double b = c.vs_paper ? paper : c.value;
    const double scale = std::abs(b) > 0.0 ? std::abs(b) : 1.0;
    const bool upper = c.op == CompareOp::Less || c.op == CompareOp::LessEqual;
    const bool strict = c.op == CompareOp::Less || c.op == CompareOp::Greater;
    double g = (upper ? value - b : b - value) / scale;
    if (strict) g += 1e-12;  // equality does not meet a strict bound
    return std::isfinite(g) ? g : 1.0;
}

GainBound parse_bound(const std::string& text, const std::string& flag) {
    const auto eq = text.find('=');
    const auto colon = text.find(':', eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || eq == 0 || colon == std::string::npos)
        throw TuneError(flag + " '" + text + "': expected KEY=LO:HI (e.g. lambda=2:50)");
    GainBound b;
    b.key = text.substr(0, eq);
    if (!parse_number(std::string_view(text).substr(eq + 1, colon - eq - 1), b.lo) ||
        !parse_number(std::string_view(text).substr(colon + 1), b.hi))
        throw TuneError(flag + " '" + text + "': LO and HI must be numbers");
    if (!(b.lo < b.hi)) throw TuneError(flag + " '" + text + "': LO must be below HI");
    return b;
}

}  // namespace suspd::tuning
