// The generic minimiser (optimiser.hpp): GN_ISRES then LN_COBYLA over the unit box.
#include "suspd/tuning/optimiser.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <stdexcept>
#include <utility>

namespace suspd::tuning {

namespace {

// What a point that could not be evaluated (a non-finite value) scores: finite, so that
// COBYLA's linear models stay usable, and far above any real value.
constexpr double kFailed = 1e10;

double sanitise(double v) noexcept { return std::isfinite(v) ? v : kFailed; }

struct Search {
    const std::vector<Variable>& vars;
    const Evaluator& evaluate;
    const OptimiserOptions& opt;
    std::vector<double> z0;
    std::size_t m = 0;  // number of constraints, from the first evaluation

    std::map<std::vector<double>, Evaluation> kept;  // every point evaluated, by unit-box position
    int evaluations = 0, repeats = 0;
    int limit = 0;                 // evaluations allowed up to the end of the current stage
    const char* stage = "start";
    bool budget_hit = false, interrupted = false;
    std::exception_ptr error;

    bool have_best = false;
    std::vector<double> best_z;
    Evaluation best;
    bool best_feasible = false;

    double unit_to_x(std::size_t i, double z) const {
        const Variable& v = vars[i];
        if (z == z0[i]) return v.start;  // the start exactly, not its round trip through log/exp
        z = std::clamp(z, 0.0, 1.0);
        const double x = v.log ? std::exp(std::log(v.lo) + z * (std::log(v.hi) - std::log(v.lo)))
                               : v.lo + z * (v.hi - v.lo);
        return std::clamp(x, v.lo, v.hi);
    }
    double x_to_unit(std::size_t i, double x) const {
        const Variable& v = vars[i];
        const double z = v.log ? (std::log(x) - std::log(v.lo)) / (std::log(v.hi) - std::log(v.lo))
                               : (x - v.lo) / (v.hi - v.lo);
        return std::clamp(z, 0.0, 1.0);
    }
    std::vector<double> to_x(const double* z) const {
        std::vector<double> x(vars.size());
        for (std::size_t i = 0; i < vars.size(); ++i) x[i] = unit_to_x(i, z[i]);
        return x;
    }

    static bool better(const Evaluation& a, bool fa, const Evaluation& b, bool fb) {
        if (fa != fb) return fa;
        if (fa) return a.objective < b.objective;
        const double va = worst_violation(a), vb = worst_violation(b);
        return va < vb || (va == vb && a.objective < b.objective);
    }

    // The result at z: kept, or evaluated now. Throws nlopt::forced_stop to end a stage.
    const Evaluation& at(const double* z) {
        std::vector<double> key(z, z + vars.size());
        if (auto it = kept.find(key); it != kept.end()) {
            ++repeats;
            return it->second;
        }
        if (evaluations >= limit) {
            budget_hit = true;
            throw nlopt::forced_stop();
        }
        if (evaluations > 0 && opt.stop_requested && opt.stop_requested()) {  // the start always
            interrupted = true;
            throw nlopt::forced_stop();
        }
        Evaluation e;
        try {
            e = evaluate(to_x(z));
        } catch (...) {
            error = std::current_exception();
            throw nlopt::forced_stop();
        }
        e.objective = sanitise(e.objective);
        for (double& g : e.constraints) g = sanitise(g);
        if (evaluations == 0) {
            m = e.constraints.size();
        } else if (e.constraints.size() != m) {
            error = std::make_exception_ptr(std::invalid_argument("the evaluator returned " +
                                                                  std::to_string(e.constraints.size()) +
                                                                  " constraints, first " + std::to_string(m)));
            throw nlopt::forced_stop();
        }
        ++evaluations;
        const bool feasible = worst_violation(e) <= 0.0;
        if (!have_best || better(e, feasible, best, best_feasible)) {
            have_best = true;
            best = e;
            best_z = key;
            best_feasible = feasible;
        }
        auto [it, inserted] = kept.emplace(std::move(key), std::move(e));
        (void)inserted;
        if (opt.progress) {
            OptimiserProgress p;
            p.evaluations = evaluations;
            p.budget = opt.budget;
            p.stage = stage;
            p.feasible = best_feasible;
            p.best = best_feasible ? best.objective : worst_violation(best);
            opt.progress(p);
        }
        return it->second;
    }

    static double objective_cb(unsigned /*n*/, const double* z, double* /*grad*/, void* data) {
        return static_cast<Search*>(data)->at(z).objective;
    }
    static void constraints_cb(unsigned m, double* out, unsigned /*n*/, const double* z, double* /*grad*/,
                               void* data) {
        const Evaluation& e = static_cast<Search*>(data)->at(z);
        for (unsigned i = 0; i < m; ++i) out[i] = e.constraints[i];
    }

    // Runs one NLopt stage; returns its result code (FORCED_STOP when it was ended).
    nlopt::result run(nlopt::opt& o, std::vector<double> start) {
        const auto n = static_cast<unsigned>(vars.size());
        o.set_lower_bounds(std::vector<double>(n, 0.0));
        o.set_upper_bounds(std::vector<double>(n, 1.0));
        o.set_min_objective(&Search::objective_cb, this);
        if (m > 0) o.add_inequality_mconstraint(&Search::constraints_cb, this, std::vector<double>(m, 0.0));
        // Our own count of distinct points ends a stage; NLopt's count (repeats included)
        // only guards against a stage that would loop on kept points.
        o.set_maxeval(20 * std::max(1, opt.budget) + 100);
        double f = 0.0;
        try {
            return o.optimize(start, f);
        } catch (const nlopt::forced_stop&) {
            if (error) std::rethrow_exception(error);
            return nlopt::FORCED_STOP;
        } catch (const nlopt::roundoff_limited&) {
            return nlopt::ROUNDOFF_LIMITED;
        }
    }
};

}  // namespace

double worst_violation(const Evaluation& e) noexcept {
    double w = -std::numeric_limits<double>::infinity();
    for (double g : e.constraints) w = std::max(w, g);
    return w;
}

Evaluator make_evaluator(std::function<double(const std::vector<double>&)> objective,
                         std::vector<std::function<double(const std::vector<double>&)>> constraints) {
    return [objective = std::move(objective), constraints = std::move(constraints)](const std::vector<double>& x) {
        Evaluation e;
        e.objective = objective(x);
        for (const auto& c : constraints) e.constraints.push_back(c(x));
        return e;
    };
}

OptimiserResult minimise(const std::vector<Variable>& vars, const Evaluator& evaluate,
                         const OptimiserOptions& options) {
    if (vars.empty()) throw std::invalid_argument("nothing to optimise: no variables");
    for (const Variable& v : vars) {
        if (!(std::isfinite(v.lo) && std::isfinite(v.hi) && v.lo < v.hi))
            throw std::invalid_argument(v.name + ": bounds must be finite with lo < hi");
        if (v.log && !(v.lo > 0.0)) throw std::invalid_argument(v.name + ": a log scale needs lo > 0");
        if (!(v.start >= v.lo && v.start <= v.hi))
            throw std::invalid_argument(v.name + ": the start is outside [lo, hi]");
    }
    if (options.budget < 1) throw std::invalid_argument("the budget must be at least 1 evaluation");
    if (!(options.global_fraction >= 0.0 && options.global_fraction <= 1.0))
        throw std::invalid_argument("global_fraction must be in [0, 1]");
    if (!(options.local_step > 0.0 && options.local_step <= 1.0))
        throw std::invalid_argument("local_step must be in (0, 1]");

    Search s{vars, evaluate, options, {}, 0, {}, 0, 0, 0, "start", false, false, nullptr, false, {}, {}, false};
    const std::size_t n = vars.size();
    s.z0.resize(n);
    for (std::size_t i = 0; i < n; ++i) s.z0[i] = s.x_to_unit(i, vars[i].start);

    OptimiserResult res;
    // The start first: it tells how many constraints there are.
    s.limit = 1;
    try {
        (void)s.at(s.z0.data());
    } catch (const nlopt::forced_stop&) {
        if (s.error) std::rethrow_exception(s.error);
    }

    const int budget = options.budget;
    int global = static_cast<int>(std::lround(options.global_fraction * budget));
    unsigned population = options.population;
    if (population == 0) {
        // About five generations of the global budget, never fewer than n + 2 individuals
        // (ISRES keeps the best seventh), never more than NLopt's default 20 (n + 1).
        const auto want = static_cast<unsigned>(std::max(1, global / 5));
        population = std::clamp(want, static_cast<unsigned>(n + 2), static_cast<unsigned>(20 * (n + 1)));
    }
    if (global < static_cast<int>(population) + 1) global = 0;  // not even one generation: local only
    std::string algorithm;

    if (global > 0 && !s.interrupted && s.evaluations < budget) {
        s.stage = "global";
        s.limit = std::min(budget, global);
        nlopt::srand(options.seed);
        nlopt::opt o(nlopt::GN_ISRES, static_cast<unsigned>(n));
        o.set_population(population);
        (void)s.run(o, s.z0);  // ISRES takes the start as its first individual
        algorithm = "GN_ISRES (population " + std::to_string(population) + ", " + std::to_string(s.evaluations) +
                    " evaluations)";
    }

    std::string reason = "budget";
    const int before_local = s.evaluations;
    int local_runs = 0;
    while (!s.interrupted && s.evaluations < budget) {
        s.stage = "local";
        s.limit = budget;
        s.budget_hit = false;
        nlopt::opt o(nlopt::LN_COBYLA, static_cast<unsigned>(n));
        o.set_initial_step(std::vector<double>(n, options.local_step / (1 << std::min(local_runs, 4))));
        o.set_xtol_abs(std::vector<double>(n, options.xtol));
        const Evaluation best_before = s.best;
        const bool feasible_before = s.best_feasible;
        const int evals_before = s.evaluations;
        (void)s.run(o, s.best_z);
        ++local_runs;
        if (s.budget_hit || s.interrupted) break;
        const bool improved = Search::better(s.best, s.best_feasible, best_before, feasible_before);
        if (!improved || s.evaluations == evals_before || local_runs > options.local_restarts) {
            reason = "converged";
            break;
        }
    }
    if (local_runs > 0) {
        if (!algorithm.empty()) algorithm += " + ";
        algorithm += "LN_COBYLA (" + std::to_string(s.evaluations - before_local) + " evaluations";
        if (local_runs > 1) algorithm += ", " + std::to_string(local_runs) + " runs";
        algorithm += ")";
    }
    if (algorithm.empty()) algorithm = "start only";
    if (s.interrupted) reason = "interrupted";

    res.x = s.to_x(s.best_z.data());
    res.at_x = s.best;
    res.feasible = s.best_feasible;
    res.evaluations = s.evaluations;
    res.repeats = s.repeats;
    res.interrupted = s.interrupted;
    res.stop_reason = reason;
    res.algorithm = algorithm;
    return res;
}

}  // namespace suspd::tuning
