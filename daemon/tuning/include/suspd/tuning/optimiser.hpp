// A bounded, constrained, derivative-free minimiser over NLopt (docs/tune.md): a global
// stage (GN_ISRES, which handles the constraints itself) and then a local one (LN_COBYLA,
// which does too) from the best point found, within a budget of distinct evaluations.
// Knows nothing of gains or scenarios: `suspd tune` (tune.hpp) is built on it.
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace suspd::tuning {

// One search variable: closed bounds lo < hi, a start inside them, searched linearly or on
// a log scale (log needs lo > 0). The optimisers see every variable mapped onto [0, 1].
struct Variable {
    std::string name;
    double lo = 0.0;
    double hi = 1.0;
    double start = 0.5;
    bool log = false;
};

// The objective and the constraint values at one point; the point is feasible when every
// constraint value is <= 0. Non-finite values are taken as +infinity (a failed point).
struct Evaluation {
    double objective = 0.0;
    std::vector<double> constraints;
};

// Evaluates one point (physical units, the variables' order). Called from one thread at a
// time, never twice for the same point: the minimiser keeps every result (NLopt asks for
// the objective and the constraints of a point separately).
using Evaluator = std::function<Evaluation(const std::vector<double>& x)>;

// The same from a separate objective and constraints (each <= 0 when met).
Evaluator make_evaluator(std::function<double(const std::vector<double>&)> objective,
                         std::vector<std::function<double(const std::vector<double>&)>> constraints);

struct OptimiserProgress {
    int evaluations = 0;     // distinct points evaluated so far
    int budget = 0;
    const char* stage = "";  // "global" | "local"
    bool feasible = false;   // a feasible point has been found
    double best = 0.0;       // its objective (feasible) or the least worst violation (not)
};

struct OptimiserOptions {
    int budget = 200;               // distinct points evaluated, the start included
    double global_fraction = 0.4;   // share of the budget for the global stage; 0: local only
    unsigned population = 0;        // ISRES population; 0: from the budget and the dimension
    unsigned long seed = 1;         // NLopt's random numbers (ISRES)
    double local_step = 0.1;        // COBYLA's initial step, in the unit box
    double xtol = 1e-4;             // COBYLA's convergence, in the unit box
    int local_restarts = 3;         // COBYLA restarts from the best point while it improves
    std::function<bool()> stop_requested;                    // polled before each evaluation
    std::function<void(const OptimiserProgress&)> progress;  // after each evaluation
};

struct OptimiserResult {
    std::vector<double> x;      // the best feasible point; if none, the least infeasible
    Evaluation at_x;
    bool feasible = false;
    int evaluations = 0;        // distinct points evaluated
    int repeats = 0;            // requests answered from the kept results
    bool interrupted = false;   // stop_requested() said so
    std::string stop_reason;    // "budget" | "converged" | "interrupted"
    std::string algorithm;      // what ran, e.g. "GN_ISRES (population 24, 80 evaluations) + LN_COBYLA (120)"
};

// Minimises over the box. Throws std::invalid_argument for bad variables or options, and
// rethrows what the evaluator throws. Deterministic for the same inputs and seed.
OptimiserResult minimise(const std::vector<Variable>& vars, const Evaluator& evaluate,
                         const OptimiserOptions& options);

// The worst constraint value (<= 0: feasible); -infinity without constraints.
double worst_violation(const Evaluation& e) noexcept;

}  // namespace suspd::tuning
