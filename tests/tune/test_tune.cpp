// suspd tune: the generic minimiser on known problems, and the gains/scenario layer on
// short scenarios with tiny budgets (constraints met, file round trip, determinism, errors).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "suspd/config/gains_text.hpp"
#include "suspd/config/scenario.hpp"
#include "suspd/control/gain_table.hpp"
#include "suspd/offline/sim_run.hpp"
#include "suspd/tuning/optimiser.hpp"
#include "suspd/tuning/tune.hpp"
#include "suspd/tuning/tune_report.hpp"

using namespace suspd;
using namespace suspd::tuning;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

// A quadratic bowl at (2, 1) cut by x + y <= 2: the minimum is (1.5, 0.5), f = 0.5.
Evaluator bowl(int* calls, std::set<std::vector<double>>* seen) {
    return [calls, seen](const std::vector<double>& x) {
        if (calls != nullptr) ++*calls;
        if (seen != nullptr) seen->insert(x);
        Evaluation e;
        e.objective = (x[0] - 2.0) * (x[0] - 2.0) + (x[1] - 1.0) * (x[1] - 1.0);
        e.constraints = {x[0] + x[1] - 2.0};
        return e;
    };
}

std::vector<Variable> bowl_vars() {
    return {Variable{"x", 0.1, 10.0, 0.2, true}, Variable{"y", -2.0, 3.0, -1.0, false}};
}

// paper-bump shortened to 3 s, two constant masses: small enough for a test.
TuneOptions short_bump() {
    TuneOptions o;
    o.scenarios = {"paper-bump"};
    o.sets = {{"duration", "3"}};
    o.masses = {20.0, 40.0};
    o.params = {"lambda", "eta"};
    o.budget = 10;
    o.jobs = 2;
    o.seed = 7;
    o.global_fraction = 0.0;  // COBYLA from the paper's gains
    return o;
}

std::string temp_path(const char* name) {
    return (std::filesystem::temp_directory_path() / (std::string("suspd-test-tune-") + name)).string();
}

bool same_gains(const control::Gains& a, const control::Gains& b) {
    for (const control::GainField& f : control::gain_fields())
        if (f.get(a) != f.get(b)) return false;
    return true;
}

}  // namespace

TEST_CASE("tune: the minimiser finds a constrained minimum with a log-scale variable", "[tune][optimiser]") {
    OptimiserOptions o;
    o.budget = 400;
    o.global_fraction = 0.25;
    o.seed = 3;
    const OptimiserResult r = minimise(bowl_vars(), bowl(nullptr, nullptr), o);
    REQUIRE(r.feasible);
    CHECK_THAT(r.x[0], WithinAbs(1.5, 2e-3));
    CHECK_THAT(r.x[1], WithinAbs(0.5, 2e-3));
    CHECK_THAT(r.at_x.objective, WithinAbs(0.5, 1e-4));
    CHECK(r.at_x.constraints[0] <= 0.0);
    CHECK_THAT(r.algorithm, Catch::Matchers::Contains("GN_ISRES") && Catch::Matchers::Contains("LN_COBYLA"));
}

TEST_CASE("tune: the minimiser finds an unconstrained minimum from separate functions", "[tune][optimiser]") {
    // (ln x - ln 5)^2 + (y - 3)^2: minimum at x = 5, y = 3 (both about as wide in the unit
    // box: COBYLA's linear models converge slowly on a badly scaled bowl).
    const Evaluator ev = make_evaluator(
        [](const std::vector<double>& x) {
            return std::pow(std::log(x[0]) - std::log(5.0), 2) + (x[1] - 3.0) * (x[1] - 3.0);
        },
        {});
    OptimiserOptions o;
    o.budget = 200;
    o.global_fraction = 0.0;
    const OptimiserResult r =
        minimise({Variable{"x", 0.01, 100.0, 1.0, true}, Variable{"y", 0.0, 10.0, 9.0, false}}, ev, o);
    REQUIRE(r.feasible);
    INFO(r.stop_reason << " after " << r.evaluations << ": " << r.algorithm);
    CHECK_THAT(r.x[0], WithinRel(5.0, 1e-3));
    CHECK_THAT(r.x[1], WithinAbs(3.0, 3e-3));
}

TEST_CASE("tune: the minimiser evaluates each point once, the start first, within the budget", "[tune][optimiser]") {
    int calls = 0;
    std::set<std::vector<double>> seen;
    std::vector<double> first;
    const Evaluator inner = bowl(&calls, &seen);
    const Evaluator ev = [&](const std::vector<double>& x) {
        if (first.empty()) first = x;
        return inner(x);
    };
    OptimiserOptions o;
    o.budget = 37;
    o.global_fraction = 0.5;
    const OptimiserResult r = minimise(bowl_vars(), ev, o);
    CHECK(r.evaluations == 37);
    CHECK(calls == 37);
    CHECK(seen.size() == 37u);  // never the same point twice
    CHECK(r.stop_reason == "budget");
    REQUIRE(first.size() == 2u);
    CHECK(first[0] == 0.2);  // the start exactly, not through log/exp
    CHECK(first[1] == -1.0);
}

TEST_CASE("tune: the minimiser is deterministic for a seed and stops when asked", "[tune][optimiser]") {
    OptimiserOptions o;
    o.budget = 60;
    o.global_fraction = 0.5;
    o.seed = 11;
    const OptimiserResult a = minimise(bowl_vars(), bowl(nullptr, nullptr), o);
    const OptimiserResult b = minimise(bowl_vars(), bowl(nullptr, nullptr), o);
    CHECK(a.x == b.x);
    CHECK(a.at_x.objective == b.at_x.objective);

    int calls = 0;
    o.stop_requested = [&calls] { return calls >= 5; };
    const OptimiserResult s = minimise(bowl_vars(), bowl(&calls, nullptr), o);
    CHECK(s.interrupted);
    CHECK(s.stop_reason == "interrupted");
    CHECK(s.evaluations == 5);
    CHECK(s.x.size() == 2u);
}

TEST_CASE("tune: the minimiser rejects bad variables and options", "[tune][optimiser]") {
    OptimiserOptions o;
    CHECK_THROWS_AS(minimise({}, bowl(nullptr, nullptr), o), std::invalid_argument);
    CHECK_THROWS_AS(minimise({Variable{"x", 0.0, 1.0, 0.5, true}}, bowl(nullptr, nullptr), o), std::invalid_argument);
    CHECK_THROWS_AS(minimise({Variable{"x", 0.0, 1.0, 2.0, false}}, bowl(nullptr, nullptr), o), std::invalid_argument);
    o.budget = 0;
    CHECK_THROWS_AS(minimise(bowl_vars(), bowl(nullptr, nullptr), o), std::invalid_argument);
}

TEST_CASE("tune: constraints parse, compare and give margins", "[tune]") {
    const MetricConstraint a = parse_constraint("peak_rsd<0.8");
    CHECK(a.metric == "peak_rsd");
    CHECK(a.op == CompareOp::Less);
    CHECK(a.value == 0.8);
    CHECK(constraint_met(a, 0.79, 0));
    CHECK_FALSE(constraint_met(a, 0.8, 0));
    CHECK(constraint_margin(a, 0.8, 0) > 0.0);
    CHECK(constraint_margin(a, 0.4, 0) < 0.0);
    const MetricConstraint b = parse_constraint("sat_frac <= paper");
    CHECK(b.vs_paper);
    CHECK(b.op == CompareOp::LessEqual);
    CHECK(constraint_met(b, 0.0, 0.0));
    CHECK_FALSE(constraint_met(b, 0.01, 0.0));
    CHECK(parse_constraint("rms_acc>=1e-3").op == CompareOp::GreaterEqual);
    CHECK(parse_constraint("rms_acc>2").op == CompareOp::Greater);
    CHECK_FALSE(constraint_met(parse_constraint("rms_acc>2"), 1.0, 0));
}

TEST_CASE("tune: bad input gives clear errors", "[tune]") {
    CHECK_THROWS_WITH(parse_constraint("peak_rsd=0.8"), Catch::Matchers::Contains("expected METRIC<VALUE"));
    CHECK_THROWS_WITH(parse_constraint("peak_rds<0.8"), Catch::Matchers::Contains("unknown metric 'peak_rds'"));
    CHECK_THROWS_WITH(parse_constraint("peak_rsd<abc"), Catch::Matchers::Contains("'abc' is not a number"));
    CHECK_THROWS_WITH(parse_constraint("<0.8"), Catch::Matchers::Contains("no metric"));
    CHECK_THROWS_WITH(parse_bound("lambda=5"), Catch::Matchers::Contains("KEY=LO:HI"));
    CHECK_THROWS_WITH(parse_bound("lambda=9:2"), Catch::Matchers::Contains("LO must be below HI"));
    CHECK_THROWS_WITH(metric_value(control::Metrics{}, "rms"), Catch::Matchers::Contains("known: peak_acc"));

    TuneOptions o = short_bump();
    o.scenarios = {"no-such-road"};
    CHECK_THROWS_WITH(Tuner(o), Catch::Matchers::Contains("unknown scenario 'no-such-road'"));
    o = short_bump();
    o.params = {"lambda", "switching"};
    CHECK_THROWS_WITH(Tuner(o), Catch::Matchers::Contains("'switching' is not a numeric gain"));
    o = short_bump();
    o.params = {"lamda"};
    CHECK_THROWS_WITH(Tuner(o), Catch::Matchers::Contains("tunable: lambda, eta"));
    o = short_bump();
    o.bounds = {parse_bound("lambda=1:500")};
    CHECK_THROWS_WITH(Tuner(o), Catch::Matchers::Contains("outside the gain table's (0, 200]"));
    o = short_bump();
    o.bounds = {parse_bound("v1=1:5")};
    CHECK_THROWS_WITH(Tuner(o), Catch::Matchers::Contains("not one of the gains tuned"));
    o = short_bump();
    o.objective = "comfort";
    CHECK_THROWS_WITH(Tuner(o), Catch::Matchers::Contains("unknown metric 'comfort'"));
    o = short_bump();
    o.masses = {-3.0};
    CHECK_THROWS_AS(Tuner(o), TuneError);
    o = short_bump();
    o.sensors = "perfect";
    CHECK_THROWS_WITH(Tuner(o), Catch::Matchers::Contains("allowed: ideal, bench, stress"));
    o = short_bump();
    o.controller = control::ControllerKind::Passive;
    CHECK_THROWS_WITH(Tuner(o), Catch::Matchers::Contains("passive has no gains"));
}

TEST_CASE("tune: the search space comes from the gain table, narrowed by --bounds", "[tune]") {
    TuneOptions o = short_bump();
    o.bounds = {parse_bound("eta=5:60")};
    const Tuner t(o);
    REQUIRE(t.variables().size() == 2u);
    const Variable& lambda = t.variables()[0];
    CHECK(lambda.name == "lambda");
    CHECK(lambda.log);
    CHECK(lambda.hi == 200.0);
    CHECK(lambda.lo > 0.0);
    CHECK(lambda.start == 10.0);  // the paper's
    const Variable& eta = t.variables()[1];
    CHECK(eta.lo == 5.0);
    CHECK(eta.hi == 60.0);
    CHECK(eta.start == 20.0);
}

TEST_CASE("tune: a short tuning run meets its constraints on every case", "[tune]") {
    TuneOptions o = short_bump();
    // Tighter than the paper's gains manage on this road, so the constraint binds.
    o.constraints = {parse_constraint("peak_rsd<0.3"), parse_constraint("sat_frac<=paper")};
    o.budget = 14;
    Tuner t(o);
    const TuneResult r = t.run();
    CHECK(r.evaluations <= 14);
    REQUIRE(r.cases.size() == 2u);
    if (!r.feasible) {
        // Nothing feasible within the budget is allowed, but it must be said, not hidden.
        for (const auto& c : r.cases) INFO(c.scenario << " " << c.mass << " rsd " << c.tuned.peak_rsd);
        FAIL("no feasible gains found");
    }
    // Checked independently: each case simulated again with the tuned gains.
    for (const double m : {20.0, 40.0}) {
        config::ScenarioOptions so;
        const auto num = [](double v) {
            char b[32];
            std::snprintf(b, sizeof b, "%.17g", v);
            return std::string(b);
        };
        so.sets = {{"duration", "3"}, {"sensors.level", "bench"}, {"plant.ms0", num(m)}, {"plant.mass_amp", "0"}};
        so.sets.push_back({"model.ms0", "30"});  // the controller keeps the nominal mass, as tune does
        config::Scenario sc = config::load_scenario("paper-bump", so);
        const daemon::SimRunResult paper = daemon::run_scenario(sc, control::ControllerKind::SmcNdob, nullptr);
        sc.gains = r.gains;
        const daemon::SimRunResult tuned = daemon::run_scenario(sc, control::ControllerKind::SmcNdob, nullptr);
        INFO("mass " << m);
        CHECK_FALSE(tuned.plant_failed);
        CHECK(tuned.fault.empty());
        CHECK(tuned.metrics.peak_rsd < 0.3);
        CHECK(tuned.metrics.sat_frac <= paper.metrics.sat_frac);
    }
    // The report covers the shipped scenarios, with the tuning cases first.
    const std::vector<CaseReport> rep = t.compare(r.gains, {"paper-sin"});
    REQUIRE(rep.size() >= 5u);  // paper-bump at 20, 40, as file; paper-sin at 20, 40, as file
    CHECK(rep.front().scenario == "paper-bump");
    CHECK(rep.front().tuned_on);
    CHECK(rep.back().scenario == "paper-sin");
    CHECK_FALSE(rep.back().tuned_on);
    CHECK(rep.front().tuned.peak_rsd == r.cases.front().tuned.peak_rsd);
    const std::string text = report_text(t, r, rep);
    CHECK_THAT(text, Catch::Matchers::Contains("paper-sin, 20 kg (not tuned on)"));
    const auto j = result_json(t, r, rep);
    CHECK(j["evaluations"] == r.evaluations);
    CHECK(j["cases"].size() == 2u);
    CHECK(j["gains"]["lambda"] == r.gains.lambda);
}

TEST_CASE("tune: the gain file round-trips through the config loader exactly", "[tune]") {
    TuneOptions o = short_bump();
    o.budget = 3;
    Tuner t(o);
    TuneResult r = t.run();
    // Values with every digit used, as the search produces them.
    r.gains.lambda = 1.0 / 3.0;
    r.gains.eta = 23.456789012345678;
    r.gains.phi = 0.07000000000000001;
    r.gains.v1 = 123.45678901234567;
    const std::string path = temp_path("gains.yaml");
    const std::string comment = gains_comment(t, r, "suspd tune --scenario paper-bump", "2025-01-01T00:00:00Z");
    {
        std::ofstream f(path);
        f << config::gains_file_text(r.gains, comment);
    }
    const control::Gains back = config::load_gains_file(path);
    CHECK(same_gains(back, r.gains));
    std::ifstream f(path);
    std::string first;
    std::getline(f, first);
    CHECK_THAT(first, Catch::Matchers::Contains("# Gains found by `suspd tune`"));
    CHECK_THAT(comment, Catch::Matchers::Contains("NLopt"));
    CHECK_THAT(comment, Catch::Matchers::Contains("seed 7"));
    CHECK_THAT(comment, Catch::Matchers::Contains("command: suspd tune --scenario paper-bump"));
    std::filesystem::remove(path);
}

TEST_CASE("tune: the same seed gives the same gains, whatever the job count", "[tune]") {
    TuneOptions o = short_bump();
    o.params = {"lambda", "eta", "v1"};
    o.budget = 12;
    o.global_fraction = 0.6;  // ISRES too: its random numbers come from the seed
    o.jobs = 2;
    const TuneResult a = Tuner(o).run();
    const TuneResult b = Tuner(o).run();
    o.jobs = 1;
    const TuneResult c = Tuner(o).run();
    CHECK(same_gains(a.gains, b.gains));
    CHECK(same_gains(a.gains, c.gains));
    CHECK(a.objective == b.objective);
    CHECK(a.objective == c.objective);
    CHECK(a.evaluations == c.evaluations);
    CHECK_THAT(a.algorithm, Catch::Matchers::Contains("GN_ISRES"));
}

TEST_CASE("tune: an interrupted run returns the best so far and says so", "[tune]") {
    TuneOptions o = short_bump();
    o.budget = 50;
    int seen = 0;
    o.progress = [&seen](const TuneProgress& p) {
        seen = p.evaluations;
        CHECK(p.budget == 50);
        CHECK(p.elapsed_s >= 0.0);
    };
    o.stop_requested = [&seen] { return seen >= 3; };
    const TuneResult r = Tuner(o).run();
    CHECK(r.interrupted);
    CHECK(r.evaluations == 3);
    CHECK(seen == 3);
    CHECK(r.feasible);  // no constraints: every run that went through is feasible
}

TEST_CASE("tune: the progress line: rewritten on a terminal, logged otherwise", "[tune]") {
    const std::string path = temp_path("progress.txt");
    std::FILE* f = std::fopen(path.c_str(), "w+");
    REQUIRE(f != nullptr);
    {
        ProgressPrinter p(f, true);
        TuneProgress tp;
        tp.budget = 10;
        tp.stage = "local";
        for (int i = 1; i <= 10; ++i) {
            tp.evaluations = i;
            p.update(tp);
        }
        p.finish();
    }
    std::fclose(f);
    std::ifstream in(path);
    const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK_THAT(s, Catch::Matchers::Contains("\rtune: 1/10 evaluations"));
    CHECK_THAT(s, Catch::Matchers::Contains("\rtune: 10/10 evaluations"));
    CHECK(s.back() == '\n');
    std::filesystem::remove(path);
    CHECK(format_duration(5.3) == "5.3 s");
    CHECK(format_duration(65) == "1 min 05 s");
}
