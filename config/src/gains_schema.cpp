// The gains schema, driven by the one gain table (control/gain_table.hpp): no field is
// named here, so a new gain needs a row there and nothing else.
#include <span>
#include <string_view>

#include "schema.hpp"
#include "suspd/control/gain_table.hpp"

namespace suspd::config::detail {

namespace {
using control::GainField;
using control::GainType;

// "adaptive.kappa" -> section "adaptive", leaf "kappa"; "lambda" -> "", "lambda".
// The table nests one level at most (test_gain_table checks).
std::pair<std::string, std::string> split_key(const char* key) {
    const std::string_view k(key);
    const std::size_t dot = k.find('.');
    if (dot == std::string_view::npos) return {"", std::string(k)};
    return {std::string(k.substr(0, dot)), std::string(k.substr(dot + 1))};
}

void read_field(Reader& r, const std::string& leaf, const GainField& f, control::Gains& g) {
    switch (f.type) {
        case GainType::Number:
            f.set(g, r.number(leaf, f.get(g), Range{f.lo, f.hi, f.lo_open, f.hi_open}, f.unit));
            break;
        case GainType::Flag: f.set(g, r.boolean(leaf, f.get(g) != 0.0) ? 1.0 : 0.0); break;
        case GainType::Choice: {
            const std::span<const char* const> names(f.choices, control::choice_count(f));
            const std::string v = r.choice(leaf, names[static_cast<std::size_t>(f.get(g))], names);
            for (std::size_t i = 0; i < names.size(); ++i)
                if (v == names[i]) f.set(g, static_cast<double>(i));
            break;
        }
    }
}

// The one cross-field rule the table cannot say (and check_gains says only when enabled).
void check_adaptive_bounds(Reader& a, const control::Gains& g) {
    if (g.adaptive.eta_max < g.adaptive.eta_min)
        a.fail("eta_max", "must be >= eta_min (" + std::to_string(g.adaptive.eta_min) + ")");
}
}  // namespace

void read_gains(Reader& r, control::Gains& g) {
    // Sections in the table's order ("adaptive"), each finished once its fields are read.
    std::vector<std::pair<std::string, Reader>> sections;
    const auto finish_sections = [&] {
        for (auto& [name, s] : sections) {
            if (name == "adaptive") check_adaptive_bounds(s, g);
            s.finish();
        }
        sections.clear();
    };
    for (const GainField& f : control::gain_fields()) {
        const auto [section, leaf] = split_key(f.key);
        if (section.empty()) {
            finish_sections();
            read_field(r, leaf, f, g);
            continue;
        }
        if (sections.empty() || sections.back().first != section) {
            finish_sections();
            sections.emplace_back(section, r.section(section));
        }
        read_field(sections.back().second, leaf, f, g);
    }
    finish_sections();
    // Eq. (31) and the cross-field rules, stated once in control/.
    if (const char* why = control::check_gains(g)) r.fail("", why);
}

YAML::Node gains_tree(const control::Gains& g) {
    YAML::Node root(YAML::NodeType::Map);
    for (const GainField& f : control::gain_fields()) {
        const auto [section, leaf] = split_key(f.key);
        // Fresh handles per level: assigning to a yaml-cpp Node rebinds it.
        YAML::Node parent = section.empty() ? root : root[section];
        const double v = f.get(g);
        switch (f.type) {
            case GainType::Number: parent[leaf] = v; break;
            case GainType::Flag: parent[leaf] = v != 0.0; break;
            case GainType::Choice: parent[leaf] = f.choices[static_cast<std::size_t>(v)]; break;
        }
    }
    return root;
}

void read_estimator(Reader& r, control::EstimatorParams& e) {
    e.accel_noise = r.number("accel_noise", e.accel_noise, Range::above(0), "m/s^2");
    e.position_noise = r.number("position_noise", e.position_noise, Range::above(0), "m");
    e.model_ac_coupling = r.boolean("model_ac_coupling", e.model_ac_coupling);
    e.ac_corner_hz = r.number("ac_corner_hz", e.ac_corner_hz, Range::at_least(0), "Hz");
    e.wheel_velocity_tau = r.number("wheel_velocity_tau", e.wheel_velocity_tau, Range::at_least(0), "s");
}

}  // namespace suspd::config::detail
