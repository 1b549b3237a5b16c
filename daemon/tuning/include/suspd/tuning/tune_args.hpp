// What `suspd tune` parses from its command line, apart from the simulation: metric names,
// constraints, search bounds. Depends on control/ only, so the fuzz target builds it alone.
#pragma once
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "suspd/control/metrics.hpp"

namespace suspd::tuning {

// Bad input (an unknown scenario, gain or metric, a malformed constraint, a bound outside
// the gain table): `suspd tune` exits 2 with the message.
class TuneError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The metrics of `suspd sim`, by its JSON keys, in its table's order.
const std::vector<std::string>& metric_keys();
// Throws TuneError naming the known keys.
double metric_value(const control::Metrics& m, std::string_view key);

enum class CompareOp { Less, LessEqual, Greater, GreaterEqual };

// [SCENARIO:]METRIC<V, <=, >, >= on the tuned controller's metric of every case (of that
// scenario's cases only, with the prefix). V is a number, or `paper`: the scenario's own
// gains' value of that metric on the same case.
struct MetricConstraint {
    std::string scenario;  // empty: every case
    std::string metric;
    CompareOp op = CompareOp::Less;
    double value = 0.0;
    bool vs_paper = false;
    std::string text;  // as given
};
// Throws TuneError for anything but [SCENARIO:]METRIC OP VALUE with a known metric.
MetricConstraint parse_constraint(const std::string& text);
// Whether `value` meets c (`paper` the paper gains' value on the case, for vs_paper).
bool constraint_met(const MetricConstraint& c, double value, double paper) noexcept;
// The optimiser's form: <= 0 when met, relative to |bound| (absolute when the bound is 0).
double constraint_margin(const MetricConstraint& c, double value, double paper) noexcept;

// --bounds key=lo:hi: narrows a gain's search range inside the gain table's.
struct GainBound {
    std::string key;
    double lo = 0.0, hi = 0.0;
};
// `flag` names the option in messages (--bounds; identify's --range uses the same form).
GainBound parse_bound(const std::string& text, const std::string& flag = "--bounds");  // throws TuneError (the table check comes later)

// A finite number, spaces around allowed, nothing else: false otherwise.
bool parse_number(std::string_view s, double& out);
// The known metric keys as "a, b, c", for messages.
std::string known_metrics();

}  // namespace suspd::tuning
