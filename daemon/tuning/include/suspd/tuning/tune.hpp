// `suspd tune`: the controller's gains minimising a metric over several scenarios and
// sprung masses at once, subject to metric constraints on every case (docs/tune.md).
// Built on the generic minimiser (optimiser.hpp); each evaluation simulates every case
// with run_scenario, the cases side by side on `jobs` threads.
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "suspd/config/error.hpp"
#include "suspd/config/scenario.hpp"
#include "suspd/control/metrics.hpp"
#include "suspd/control/types.hpp"
#include "suspd/tuning/optimiser.hpp"
#include "suspd/tuning/tune_args.hpp"

namespace suspd::tuning {

struct TuneProgress {
    int evaluations = 0;
    int budget = 0;
    const char* stage = "";
    bool feasible = false;  // best: the best feasible objective, else the least violation
    double best = 0.0;
    double elapsed_s = 0.0;
    double eta_s = 0.0;     // estimated time to the end of the budget
};

struct TuneOptions {
    std::vector<std::string> scenarios;                 // names or files
    std::string plant_file;                             // over every scenario's plant
    std::string gains_file;                             // the start (else the first scenario's gains)
    std::vector<std::string> params{"lambda", "eta", "phi", "v1", "v2"};
    std::vector<GainBound> bounds;
    std::string objective = "rms_acc_w";
    bool relative = true;                               // divide each case's metric by passive's
    std::vector<MetricConstraint> constraints;
    // Constant sprung masses (kg); nullopt: the scenario's own mass law as written. Empty:
    // each scenario's ms0 - mass_amp, ms0, ms0 + mass_amp (ms0 alone when mass_amp = 0).
    std::vector<std::optional<double>> masses;
    bool worst = true;                                  // false: the mean over the cases
    int budget = 200;                                   // gain sets evaluated
    unsigned jobs = 0;                                  // 0: hardware_concurrency
    unsigned long seed = 1;
    std::string sensors = "bench";                      // ideal | bench | stress; empty: the scenario's
    control::ControllerKind controller = control::ControllerKind::SmcNdob;
    std::vector<config::Override> sets;                 // --set, on every case
    double global_fraction = 0.4;                       // of the budget for the global stage
    std::function<bool()> stop_requested;
    std::function<void(const TuneProgress&)> progress;
};

// One scenario at one mass, and what passive, the paper's gains and the tuned gains did there.
struct CaseReport {
    std::string scenario;
    std::string mass;            // "13.4 kg" or "as file" (the scenario's own mass law)
    std::optional<double> mass_kg;
    bool tuned_on = false;       // one of the tuning cases
    control::Metrics passive, paper, tuned;
    std::string paper_failure, tuned_failure;  // a non-finite plant or a supervisor fault
    double objective = 0.0;      // the tuned gains' objective on this case (ratio to passive when relative)
    double paper_objective = 0.0;
    bool feasible = true;        // the tuned gains meet every constraint here (tuning cases)
};

struct TuneResult {
    control::Gains start{}, gains{};
    std::vector<std::string> params;
    double objective = 0.0;        // aggregated over the cases (worst or mean)
    double start_objective = 0.0;  // the start gains'
    bool feasible = false;
    bool interrupted = false;
    int evaluations = 0;
    int budget = 0;
    std::string stop_reason;       // budget | converged | interrupted
    std::string algorithm;
    std::vector<CaseReport> cases; // the tuning cases
    double seconds = 0.0;
};

class Tuner {
public:
    // Checks everything and loads every case; simulates passive and the paper's gains on
    // each. Throws TuneError for bad input (config errors included).
    explicit Tuner(TuneOptions options);
    ~Tuner();
    Tuner(const Tuner&) = delete;
    Tuner& operator=(const Tuner&) = delete;

    const TuneOptions& options() const noexcept;
    const std::vector<Variable>& variables() const noexcept;
    const control::Gains& start() const noexcept;
    unsigned jobs() const noexcept;
    const std::vector<std::string>& warnings() const noexcept;
    std::string case_list() const;  // "paper-bump@13.4 kg, ..."

    // The gains with x (variables() order) set on the start.
    control::Gains gains_at(const std::vector<double>& x) const;
    // Objective and constraints of one gain set (what the optimiser sees).
    Evaluation evaluate(const control::Gains& g) const;
    TuneResult run();
    // Passive, the paper's gains and `tuned` on each scenario (the tuning ones first, then
    // the rest of `scenarios`) at the tuning masses, plus each scenario as written.
    std::vector<CaseReport> compare(const control::Gains& tuned, const std::vector<std::string>& scenarios) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Runs fn(0..n-1) on up to `jobs` threads (inline for one); rethrows the first failure by
// index. Results written by index are independent of the job count.
void parallel_for(std::size_t n, unsigned jobs, const std::function<void(std::size_t)>& fn);

}  // namespace suspd::tuning
