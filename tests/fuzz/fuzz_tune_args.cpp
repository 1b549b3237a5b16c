// libFuzzer target: bytes as the values of `suspd tune --constraint`, `--bounds` and
// `suspd identify --range` (one per line). A TuneError is the documented answer to bad
// input; any other exception, a crash or a sanitizer report is a finding. A constraint
// that parses must also evaluate without trouble on any value.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <string>
#include <string_view>

#include "suspd/tuning/tune_args.hpp"

namespace {

template <class F>
void expect_only_tune_errors(const char* what, F&& f) {
    try {
        f();
    } catch (const suspd::tuning::TuneError&) {
        // the documented answer to bad input
    } catch (const std::exception& e) {
        std::fprintf(stderr, "FINDING: %s threw: %s\n", what, e.what());
        std::abort();
    }
}

void one_line(const std::string& line) {
    using namespace suspd::tuning;
    expect_only_tune_errors("parse_constraint", [&] {
        const MetricConstraint c = parse_constraint(line);
        if (c.metric.empty()) std::abort();  // parsed means a known metric
        for (double v : {0.0, -1.0, 1e300, std::numeric_limits<double>::quiet_NaN()}) {
            const double g = constraint_margin(c, v, 0.5);
            if (!std::isfinite(g)) std::abort();  // the optimiser needs a finite margin
            (void)constraint_met(c, v, 0.5);
        }
    });
    expect_only_tune_errors("parse_bound", [&] {
        const GainBound b = parse_bound(line, "--range");
        if (!(b.lo < b.hi) || !std::isfinite(b.lo) || !std::isfinite(b.hi)) std::abort();
    });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t nl = text.find('\n', start);
        one_line(std::string(text.substr(start, nl == std::string_view::npos ? std::string_view::npos : nl - start)));
        if (nl == std::string_view::npos) break;
        start = nl + 1;
    }
    return 0;
}
