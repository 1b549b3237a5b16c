// `suspd tune`'s gains/scenario layer (tune.hpp) over the generic minimiser.
#include "suspd/tuning/tune.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <thread>
#include <utility>

#include "suspd/config/gains_text.hpp"
#include "suspd/control/gain_table.hpp"
#include "suspd/offline/sim_run.hpp"

namespace suspd::tuning {

namespace {

// What a case scores when its run failed (a non-finite plant, a supervisor fault) or the
// gains are unusable: a hundred times passive, far above anything real, still finite.
constexpr double kFailedCase = 100.0;

std::string mass_label(const std::optional<double>& m) {
    if (!m) return "as file";
    char buf[48];
    std::snprintf(buf, sizeof buf, "%g kg", *m);
    return buf;
}

std::string tunable_keys() {
    std::string s;
    for (const control::GainField& f : control::gain_fields())
        if (f.type == control::GainType::Number) s += (s.empty() ? "" : ", ") + std::string(f.key);
    return s;
}

struct Outcome {
    control::Metrics m{};
    std::string failure;  // empty: the run went through
    bool ok() const noexcept { return failure.empty(); }
};

Outcome simulate(const config::Scenario& base, const std::shared_ptr<const sim::Road>& road,
                 const control::Gains* gains, control::ControllerKind kind) {
    config::Scenario sc = base;
    if (gains != nullptr) sc.gains = *gains;
    daemon::SimRunExtras extras;
    extras.road = road;
    const daemon::SimRunResult r = daemon::run_scenario(sc, kind, nullptr, extras);
    Outcome o;
    o.m = r.metrics;
    char buf[160];
    if (r.plant_failed) {
        std::snprintf(buf, sizeof buf, "the plant went non-finite at t = %.4f s (state %s)", r.fail_time,
                      r.fail_state.c_str());
        o.failure = buf;
    } else if (!r.fault.empty()) {
        std::snprintf(buf, sizeof buf, "supervisor fault %s at t = %.4f s", r.fault.c_str(), r.fault_time);
        o.failure = buf;
    }
    return o;
}

bool same_scenario(const std::string& a, const std::string& b) {
    if (a == b) return true;
    try {
        std::error_code ec;
        const auto pa = std::filesystem::weakly_canonical(config::resolve_scenario(a), ec);
        const auto pb = std::filesystem::weakly_canonical(config::resolve_scenario(b), ec);
        return !ec && pa == pb;
    } catch (const config::ConfigError&) {
        return false;
    }
}

}  // namespace

void parallel_for(std::size_t n, unsigned jobs, const std::function<void(std::size_t)>& fn) {
    const std::size_t threads = std::min<std::size_t>(n, std::max(1u, jobs));
    if (threads <= 1) {
        for (std::size_t i = 0; i < n; ++i) fn(i);
        return;
    }
    std::vector<std::exception_ptr> errors(n);
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
        for (std::size_t i = next.fetch_add(1); i < n; i = next.fetch_add(1)) {
            try {
                fn(i);
            } catch (...) {
                errors[i] = std::current_exception();
            }
        }
    };
    std::vector<std::thread> pool;
    pool.reserve(threads - 1);
    for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
    for (auto& e : errors)
        if (e) std::rethrow_exception(e);
}

struct Tuner::Impl {
    TuneOptions opt;
    std::vector<Variable> vars;
    std::vector<const control::GainField*> fields;
    control::Gains start{};
    unsigned jobs = 1;
    std::vector<std::string> warnings;

    struct Case {
        std::string scenario;
        std::optional<double> mass;
        config::Scenario sc;
        std::shared_ptr<const sim::Road> road;
        Outcome passive, paper;
    };
    std::vector<Case> cases;

    config::ScenarioOptions base_options() const {
        config::ScenarioOptions so;
        so.plant_file = opt.plant_file;
        so.sets = opt.sets;
        if (!opt.sensors.empty()) so.sets.push_back({"sensors.level", opt.sensors});
        return so;
    }

    // The masses a scenario is simulated at: the options', else its own range.
    std::vector<std::optional<double>> masses_of(const config::Scenario& base) const {
        if (!opt.masses.empty()) return opt.masses;
        const double m0 = base.plant.ms0, a = base.plant.mass_amp;
        if (a > 0.0 && m0 - a > 0.0) return {m0 - a, m0, m0 + a};
        return {m0};
    }

    // The scenario at a constant mass m: the plant's ms0 = m with no mass variation, the
    // controller's design model at the scenario's nominal mass.
    config::Scenario load_case(const std::string& name, const config::Scenario& base,
                               const std::optional<double>& m) {
        config::ScenarioOptions so = base_options();
        if (!m) return config::load_scenario(name, so);
        so.sets.push_back({"plant.ms0", config::number_text(*m)});
        so.sets.push_back({"plant.mass_amp", "0"});
        so.sets.push_back({"model.ms0", config::number_text(base.model.ms0)});  // Eqs. (16)-(18) keep the nominal
        return config::load_scenario(name, so);
    }

    control::Gains gains_at(const std::vector<double>& x) const {
        control::Gains g = start;
        for (std::size_t i = 0; i < fields.size() && i < x.size(); ++i) fields[i]->set(g, x[i]);
        return g;
    }

    double case_objective(const control::Metrics& m, const control::Metrics& passive) const {
        const double v = metric_value(m, opt.objective);
        if (!opt.relative) return v;
        const double p = metric_value(passive, opt.objective);
        return p > 0.0 ? v / p : v;
    }

    double aggregate(const std::vector<double>& per_case) const {
        if (per_case.empty()) return 0.0;
        if (opt.worst) return *std::max_element(per_case.begin(), per_case.end());
        double s = 0.0;
        for (double v : per_case) s += v;
        return s / static_cast<double>(per_case.size());
    }

    // Whether constraint c applies to the cases of scenario `name` (as loaded: its name).
    bool applies(const MetricConstraint& c, const std::string& name) const {
        return c.scenario.empty() || c.scenario == name;
    }

    std::size_t constraint_count() const {
        std::size_t n = 0;
        for (const auto& cs : cases) {
            for (const MetricConstraint& c : opt.constraints) n += applies(c, cs.scenario) ? 1 : 0;
            ++n;
        }
        return n;
    }

    Evaluation evaluate(const control::Gains& g, std::vector<Outcome>* outcomes = nullptr) const {
        Evaluation e;
        const std::size_t n = cases.size();
        if (control::check_gains(g) != nullptr || control::first_out_of_bounds(g) != nullptr) {
            e.objective = kFailedCase;
            e.constraints.assign(constraint_count(), 1.0);
            return e;
        }
        std::vector<Outcome> out(n);
        parallel_for(n, jobs, [&](std::size_t i) {
            out[i] = simulate(cases[i].sc, cases[i].road, &g, opt.controller);
        });
        std::vector<double> per_case(n);
        e.constraints.reserve(constraint_count());
        for (std::size_t i = 0; i < n; ++i) {
            const bool ok = out[i].ok();
            per_case[i] = ok ? case_objective(out[i].m, cases[i].passive.m) : kFailedCase;
            for (const MetricConstraint& c : opt.constraints) {
                if (!applies(c, cases[i].scenario)) continue;
                e.constraints.push_back(ok ? constraint_margin(c, metric_value(out[i].m, c.metric),
                                                               metric_value(cases[i].paper.m, c.metric))
                                           : 1.0);
            }
            e.constraints.push_back(ok ? 0.0 : 1.0);  // the run itself: no blow-up, no supervisor fault
        }
        e.objective = aggregate(per_case);
        if (outcomes != nullptr) *outcomes = std::move(out);
        return e;
    }

    bool meets(const MetricConstraint& c, const Outcome& tuned, const Outcome& paper) const {
        return constraint_met(c, metric_value(tuned.m, c.metric), metric_value(paper.m, c.metric));
    }
};

Tuner::Tuner(TuneOptions options) : impl_(std::make_unique<Impl>()) {
    Impl& I = *impl_;
    I.opt = std::move(options);
    const TuneOptions& o = I.opt;
    I.jobs = o.jobs != 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
    if (o.scenarios.empty()) throw TuneError("no scenario: give --scenario NAME[,NAME...]");
    if (o.budget < 1) throw TuneError("--budget must be at least 1");
    if (o.controller == control::ControllerKind::Passive)
        throw TuneError("--controller passive has no gains to tune; allowed: smc, smc-ndob");
    if (!(o.global_fraction >= 0.0 && o.global_fraction <= 1.0))
        throw TuneError("the global stage's share of the budget must be in [0, 1]");
    if (!o.sensors.empty() && o.sensors != "ideal" && o.sensors != "bench" && o.sensors != "stress")
        throw TuneError("--sensors '" + o.sensors + "': allowed: ideal, bench, stress");
    (void)metric_value(control::Metrics{}, o.objective);  // a known metric
    for (const auto& m : o.masses)
        if (m && !(std::isfinite(*m) && *m > 0.0)) throw TuneError("--mass: every mass must be a positive number of kg");

    try {
        // The start: a gains file, else the first scenario's own gains (the paper's).
        const config::Scenario first = config::load_scenario(o.scenarios.front(), I.base_options());
        I.start = o.gains_file.empty() ? first.gains : config::load_gains_file(o.gains_file);

        // The search variables, from the gain table.
        if (o.params.empty()) throw TuneError("--params: no gain to tune; tunable: " + tunable_keys());
        for (const std::string& key : o.params) {
            const control::GainField* f = control::find_gain_field(key);
            if (f == nullptr || f->type != control::GainType::Number)
                throw TuneError("--params: '" + key + "' is not a numeric gain; tunable: " + tunable_keys());
            if (std::find(I.fields.begin(), I.fields.end(), f) != I.fields.end())
                throw TuneError("--params: '" + key + "' is listed twice");
            I.fields.push_back(f);
        }
        for (const GainBound& b : o.bounds) {
            const control::GainField* f = control::find_gain_field(b.key);
            if (f == nullptr || std::find(I.fields.begin(), I.fields.end(), f) == I.fields.end())
                throw TuneError("--bounds " + b.key + ": not one of the gains tuned (--params)");
        }
        for (const control::GainField* f : I.fields) {
            Variable v;
            v.name = f->key;
            // The table's range, its open ends stepped inside; a zero lower end becomes
            // 1e-4 of the upper, so that the search can run on a log scale.
            v.lo = f->lo_open ? std::nextafter(f->lo, f->hi) : f->lo;
            v.hi = f->hi_open ? std::nextafter(f->hi, f->lo) : f->hi;
            if (f->lo == 0.0 && f->hi > 0.0) v.lo = f->hi * 1e-4;
            for (const GainBound& b : o.bounds) {
                if (b.key != f->key) continue;
                char range[160];
                std::snprintf(range, sizeof range, "%s%g, %g%s", f->lo_open ? "(" : "[", f->lo, f->hi,
                              f->hi_open ? ")" : "]");
                if (!control::gain_value_ok(*f, b.lo) || !control::gain_value_ok(*f, b.hi))
                    throw TuneError("--bounds " + b.key + "=" + config::number_text(b.lo) + ":" + config::number_text(b.hi) +
                                    ": outside the gain table's " + range + " " + f->unit);
                v.lo = b.lo;
                v.hi = b.hi;
            }
            v.log = v.lo > 0.0;
            const double s = f->get(I.start);
            v.start = std::clamp(s, v.lo, v.hi);
            if (v.start != s)
                I.warnings.push_back(std::string("the start's ") + f->key + " = " + config::number_text(s) +
                                     " is outside the search range; starting from " + config::number_text(v.start));
            I.vars.push_back(v);
        }

        // Every case: each scenario at each mass.
        for (const std::string& name : o.scenarios) {
            const config::Scenario base =
                name == o.scenarios.front() ? first : config::load_scenario(name, I.base_options());
            for (const auto& m : I.masses_of(base)) {
                Impl::Case c;
                c.scenario = base.name;
                c.mass = m;
                c.sc = I.load_case(name, base, m);
                c.road = config::make_road(c.sc.road);
                I.cases.push_back(std::move(c));
            }
        }
    } catch (const config::ConfigError& e) {
        throw TuneError(e.what());
    }
    for (const MetricConstraint& c : o.constraints) {
        bool used = c.scenario.empty();
        for (const auto& cs : I.cases) used = used || cs.scenario == c.scenario;
        if (!used) {
            std::string names;
            for (const auto& cs : I.cases)
                if (names.find(cs.scenario) == std::string::npos) names += (names.empty() ? "" : ", ") + cs.scenario;
            throw TuneError("constraint '" + c.text + "': '" + c.scenario + "' is not a tuning scenario (" + names +
                            ")");
        }
    }
    // Passive and the paper's gains once per case (neither depends on the search).
    parallel_for(2 * I.cases.size(), I.jobs, [&](std::size_t k) {
        Impl::Case& c = I.cases[k / 2];
        if (k % 2 == 0)
            c.passive = simulate(c.sc, c.road, nullptr, control::ControllerKind::Passive);
        else
            c.paper = simulate(c.sc, c.road, &c.sc.gains, o.controller);
    });
    for (const auto& c : I.cases)
        if (!c.passive.ok())
            throw TuneError(c.scenario + " at " + mass_label(c.mass) + ": passive fails (" + c.passive.failure +
                            "): no reference for the objective");
}

Tuner::~Tuner() = default;

const TuneOptions& Tuner::options() const noexcept { return impl_->opt; }
const std::vector<Variable>& Tuner::variables() const noexcept { return impl_->vars; }
const control::Gains& Tuner::start() const noexcept { return impl_->start; }
unsigned Tuner::jobs() const noexcept { return impl_->jobs; }
const std::vector<std::string>& Tuner::warnings() const noexcept { return impl_->warnings; }

std::string Tuner::case_list() const {
    std::string s;
    for (const auto& c : impl_->cases) s += (s.empty() ? "" : ", ") + c.scenario + "@" + mass_label(c.mass);
    return s;
}

control::Gains Tuner::gains_at(const std::vector<double>& x) const { return impl_->gains_at(x); }

Evaluation Tuner::evaluate(const control::Gains& g) const { return impl_->evaluate(g); }

TuneResult Tuner::run() {
    Impl& I = *impl_;
    const TuneOptions& o = I.opt;
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };

    OptimiserOptions oo;
    oo.budget = o.budget;
    oo.global_fraction = o.global_fraction;
    oo.seed = o.seed;
    oo.stop_requested = o.stop_requested;
    if (o.progress) {
        oo.progress = [&](const OptimiserProgress& p) {
            TuneProgress tp;
            tp.evaluations = p.evaluations;
            tp.budget = p.budget;
            tp.stage = p.stage;
            tp.feasible = p.feasible;
            tp.best = p.best;
            tp.elapsed_s = elapsed();
            tp.eta_s = p.evaluations > 0 ? tp.elapsed_s / p.evaluations * (p.budget - p.evaluations) : 0.0;
            o.progress(tp);
        };
    }
    double start_objective = 0.0;
    bool first = true;
    const Evaluator ev = [&](const std::vector<double>& x) {
        Evaluation e = I.evaluate(I.gains_at(x));
        if (first) start_objective = e.objective;  // minimise() evaluates the start first
        first = false;
        return e;
    };
    const OptimiserResult r = minimise(I.vars, ev, oo);

    TuneResult res;
    res.start = I.start;
    res.gains = I.gains_at(r.x);
    res.params = o.params;
    res.interrupted = r.interrupted;
    res.evaluations = r.evaluations;
    res.budget = o.budget;
    res.stop_reason = r.stop_reason;
    res.algorithm = r.algorithm;
    res.start_objective = start_objective;

    // The winner once more, for its per-case figures (the same bytes as in the search).
    std::vector<Outcome> tuned;
    const Evaluation e = I.evaluate(res.gains, &tuned);
    res.objective = e.objective;
    res.feasible = worst_violation(e) <= 0.0;
    for (std::size_t i = 0; i < I.cases.size(); ++i) {
        const Impl::Case& c = I.cases[i];
        CaseReport cr;
        cr.scenario = c.scenario;
        cr.mass = mass_label(c.mass);
        cr.mass_kg = c.mass;
        cr.tuned_on = true;
        cr.passive = c.passive.m;
        cr.paper = c.paper.m;
        cr.paper_failure = c.paper.failure;
        if (i < tuned.size()) {
            cr.tuned = tuned[i].m;
            cr.tuned_failure = tuned[i].failure;
        } else {
            cr.tuned_failure = "unusable gains";
        }
        cr.objective = cr.tuned_failure.empty() ? I.case_objective(cr.tuned, cr.passive) : kFailedCase;
        cr.paper_objective = c.paper.ok() ? I.case_objective(cr.paper, cr.passive) : kFailedCase;
        cr.feasible = cr.tuned_failure.empty();
        for (const MetricConstraint& k : o.constraints)
            if (I.applies(k, c.scenario)) cr.feasible = cr.feasible && i < tuned.size() && I.meets(k, tuned[i], c.paper);
        res.feasible = res.feasible && cr.feasible;
        res.cases.push_back(std::move(cr));
    }
    res.seconds = elapsed();
    return res;
}

std::vector<CaseReport> Tuner::compare(const control::Gains& tuned, const std::vector<std::string>& scenarios) const {
    Impl& I = *impl_;
    const TuneOptions& o = I.opt;
    std::vector<std::string> names = o.scenarios;
    for (const std::string& s : scenarios) {
        bool have = false;
        for (const std::string& n : names) have = have || same_scenario(n, s);
        if (!have) names.push_back(s);
    }
    struct Row {
        CaseReport r;
        config::Scenario sc;
        std::shared_ptr<const sim::Road> road;
        Outcome passive, paper, tuned;
    };
    std::vector<Row> rows;
    try {
        for (const std::string& name : names) {
            const config::Scenario base = config::load_scenario(name, I.base_options());
            const bool tuned_on = std::find(o.scenarios.begin(), o.scenarios.end(), name) != o.scenarios.end();
            std::vector<std::optional<double>> ms = I.masses_of(base);
            if (std::find(ms.begin(), ms.end(), std::nullopt) == ms.end()) ms.push_back(std::nullopt);
            for (const auto& m : ms) {
                Row row;
                row.r.scenario = base.name;
                row.r.mass = mass_label(m);
                row.r.mass_kg = m;
                row.r.tuned_on = tuned_on && (m || std::find(o.masses.begin(), o.masses.end(), std::nullopt) !=
                                                       o.masses.end());
                row.sc = I.load_case(name, base, m);
                row.road = config::make_road(row.sc.road);
                rows.push_back(std::move(row));
            }
        }
    } catch (const config::ConfigError& e) {
        throw TuneError(e.what());
    }
    parallel_for(3 * rows.size(), I.jobs, [&](std::size_t k) {
        Row& row = rows[k / 3];
        switch (k % 3) {
            case 0: row.passive = simulate(row.sc, row.road, nullptr, control::ControllerKind::Passive); break;
            case 1: row.paper = simulate(row.sc, row.road, &row.sc.gains, o.controller); break;
            default: row.tuned = simulate(row.sc, row.road, &tuned, o.controller); break;
        }
    });
    std::vector<CaseReport> out;
    for (Row& row : rows) {
        CaseReport& r = row.r;
        r.passive = row.passive.m;
        r.paper = row.paper.m;
        r.tuned = row.tuned.m;
        r.paper_failure = row.paper.failure;
        r.tuned_failure = row.tuned.failure;
        r.objective = row.tuned.ok() ? I.case_objective(r.tuned, r.passive) : kFailedCase;
        r.paper_objective = row.paper.ok() ? I.case_objective(r.paper, r.passive) : kFailedCase;
        r.feasible = row.tuned.ok();
        for (const MetricConstraint& c : o.constraints)
            if (I.applies(c, r.scenario)) r.feasible = r.feasible && I.meets(c, row.tuned, row.paper);
        out.push_back(std::move(r));
    }
    return out;
}

}  // namespace suspd::tuning
