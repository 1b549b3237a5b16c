// The one gain table (control/gain_table.hpp): order, lookup, accessors and bounds.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "no_alloc.hpp"
#include "suspd/control/gain_table.hpp"

using namespace suspd::control;

TEST_CASE("control/gain_table: every gain, in file order", "[control][gain_table]") {
    std::vector<std::string> keys;
    for (const GainField& f : gain_fields()) keys.emplace_back(f.key);
    CHECK(keys == std::vector<std::string>{"lambda", "eta", "v1", "v2", "switching", "phi", "d1dot_tau",
                                           "adaptive.enabled", "adaptive.kappa", "adaptive.leakage",
                                           "adaptive.eta_min", "adaptive.eta_max", "valve_tau", "valve_k",
                                           "valve_filter_tau"});
    for (const GainField& f : gain_fields()) {
        INFO(f.key);
        CHECK(find_gain_field(f.key) == &f);
        CHECK(std::strlen(f.help) > 0);
        // The config reader nests one level at most ("adaptive.kappa").
        CHECK(std::count(f.key, f.key + std::strlen(f.key), '.') <= 1);
        CHECK((f.type == GainType::Choice) == (f.choices != nullptr));
        if (f.type != GainType::Number) CHECK(std::string(f.unit).empty());
        if (f.type == GainType::Number) CHECK(!std::string(f.unit).empty());
    }
    CHECK(find_gain_field("lamda") == nullptr);
    CHECK(find_gain_field("") == nullptr);
    CHECK(find_gain_field("adaptive") == nullptr);
}

TEST_CASE("control/gain_table: get and set reach exactly their own member", "[control][gain_table]") {
    for (const GainField& f : gain_fields()) {
        INFO(f.key);
        Gains g;
        // A legal value different from the default: the other end of the range, the other
        // flag, the other choice.
        const double def = f.get(g);
        const double v = f.type == GainType::Number ? (def == f.hi ? f.lo + 1e-3 : f.hi) : 1.0 - def;
        REQUIRE(gain_value_ok(f, v));
        f.set(g, v);
        CHECK(f.get(g) == v);
        const Gains ref;
        for (const GainField& other : gain_fields())
            if (&other != &f) CHECK(other.get(g) == other.get(ref));
    }
}

TEST_CASE("control/gain_table: the defaults and the paper's gains are inside the bounds", "[control][gain_table]") {
    CHECK(first_out_of_bounds(Gains{}) == nullptr);
    Gains paper;  // Section 4.1 with the sign law: lambda 10, eta 20, v = diag(2, 2)
    paper.switching = SwitchingKind::Sign;
    CHECK(first_out_of_bounds(paper) == nullptr);
}

TEST_CASE("control/gain_table: physically sensible upper bounds", "[control][gain_table]") {
    // Safety review: eta = 1e6, lambda = 1e4 used to pass. The valve's authority is
    // g * 5 V = Aas kin / ms0 * 5 = 47 m/s^2 (Table 1): eta 200 is four times that.
    CHECK(DesignModel{}.g() * 5.0 == Approx(47.0));
    struct Bound { const char* key; double hi; };
    for (const Bound b : {Bound{"lambda", 200}, Bound{"eta", 200}, Bound{"v1", 1000}, Bound{"v2", 1000},
                          Bound{"phi", 10}, Bound{"d1dot_tau", 1}, Bound{"adaptive.kappa", 1e4},
                          Bound{"adaptive.leakage", 100}, Bound{"adaptive.eta_min", 200},
                          Bound{"adaptive.eta_max", 200}, Bound{"valve_tau", 0.5}, Bound{"valve_k", 1e4},
                          Bound{"valve_filter_tau", 0.1}}) {
        INFO(b.key);
        const GainField* f = find_gain_field(b.key);
        REQUIRE(f != nullptr);
        CHECK(f->hi == b.hi);
        CHECK_FALSE(f->hi_open);
        CHECK(gain_value_ok(*f, b.hi));
        CHECK_FALSE(gain_value_ok(*f, std::nextafter(b.hi, 1e300)));
        CHECK_FALSE(gain_value_ok(*f, std::nan("")));
        CHECK_FALSE(gain_value_ok(*f, INFINITY));
    }
    // Eq. (31): strictly positive where the stability proof needs it; 0 allowed where it means "off".
    for (const char* k : {"lambda", "eta", "v1", "v2", "phi", "adaptive.eta_min", "adaptive.eta_max", "valve_k"}) {
        INFO(k);
        CHECK_FALSE(gain_value_ok(*find_gain_field(k), 0.0));
    }
    for (const char* k : {"d1dot_tau", "adaptive.kappa", "adaptive.leakage", "valve_tau", "valve_filter_tau"}) {
        INFO(k);
        CHECK(gain_value_ok(*find_gain_field(k), 0.0));
        CHECK_FALSE(gain_value_ok(*find_gain_field(k), -1e-9));
    }
    Gains g;
    g.eta = 1e6;
    REQUIRE(first_out_of_bounds(g) != nullptr);
    CHECK(std::string(first_out_of_bounds(g)->key) == "eta");
    g = Gains{};
    g.lambda = 1e4;
    CHECK(std::string(first_out_of_bounds(g)->key) == "lambda");
}

TEST_CASE("control/gain_table: switching is spelled in one place", "[control][gain_table]") {
    CHECK(std::string(switching_name(SwitchingKind::Sign)) == "sign");
    CHECK(std::string(switching_name(SwitchingKind::Sat)) == "sat");
    for (SwitchingKind k : {SwitchingKind::Sign, SwitchingKind::Sat}) {
        SwitchingKind back = k == SwitchingKind::Sign ? SwitchingKind::Sat : SwitchingKind::Sign;
        REQUIRE(parse_switching(switching_name(k), back));
        CHECK(back == k);
    }
    SwitchingKind out = SwitchingKind::Sat;
    CHECK_FALSE(parse_switching("SIGN", out));
    CHECK_FALSE(parse_switching("", out));
    CHECK_FALSE(parse_switching("sat ", out));
    CHECK(out == SwitchingKind::Sat);

    // The table's choice names are those very strings, and its index round-trips the kind.
    const GainField& f = *find_gain_field("switching");
    REQUIRE(choice_count(f) == 2);
    std::set<std::string> names;
    for (std::size_t i = 0; i < choice_count(f); ++i) {
        Gains g;
        f.set(g, static_cast<double>(i));
        CHECK(std::string(f.choices[i]) == switching_name(g.switching));
        CHECK(f.get(g) == static_cast<double>(i));
        names.insert(f.choices[i]);
    }
    CHECK(names == std::set<std::string>{"sat", "sign"});
    CHECK_FALSE(gain_value_ok(f, 2.0));
    CHECK_FALSE(gain_value_ok(f, 0.5));
    Gains g;
    f.set(g, 7.0);  // not an index: ignored, never undefined
    CHECK(g.switching == Gains{}.switching);
}

TEST_CASE("control/gain_table: lookups allocate nothing (usable from the loop)", "[control][gain_table]") {
    Gains g;
    double sum = 0.0;
    std::size_t allocations = 0;
    {
        suspd::test::NoAllocScope scope;
        for (const GainField& f : gain_fields()) sum += f.get(g);
        sum += find_gain_field("adaptive.eta_max") != nullptr ? 1.0 : 0.0;
        sum += first_out_of_bounds(g) == nullptr ? 1.0 : 0.0;
        SwitchingKind k{};
        sum += parse_switching("sign", k) ? 1.0 : 0.0;
        allocations = scope.allocations();
    }
    CHECK(allocations == 0);
    CHECK(sum > 0.0);
}
