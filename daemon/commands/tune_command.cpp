// `suspd tune` (issue: model-based tuning): gains minimising a metric over several scenarios
// and sprung masses at once, under metric constraints on every case (docs/tune.md).
#include "tune_command.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include "commands.hpp"
#include "suspd/config/error.hpp"
#include "suspd/config/gains_text.hpp"
#include "suspd/config/scenario.hpp"
#include "suspd/control/gain_table.hpp"
#include "suspd/tuning/tune.hpp"
#include "suspd/tuning/tune_report.hpp"

namespace suspd::daemon {

struct TuneArgs {
    std::string scenarios;
    std::string plant;
    std::string gains;
    std::string params = "lambda,eta,phi,v1,v2";
    std::vector<std::string> bounds;
    std::string objective = "rms_acc_w";
    bool absolute = false;
    std::vector<std::string> constraints;
    std::string masses;
    bool worst = false;
    bool mean = false;
    int budget = 200;
    unsigned jobs = 0;
    unsigned long seed = 1;
    std::string out = "gains.yaml";
    std::string sensors = "bench";
    std::string controller = "smc-ndob";
    std::vector<std::string> sets;
    double global_fraction = 0.4;
    bool json = false;
};

TuneArgs& add_tune_command(CLI::App& app) {
    static TuneArgs a;
    CLI::App* s = app.add_subcommand(
        "tune", "Tune the controller's gains on the simulated bench over several scenarios and masses at once");
    s->add_option("--scenario", a.scenarios, "Scenarios to tune on: NAME[,NAME...] (names or files)")->required();
    s->add_option("--plant", a.plant, "Plant file (what `suspd identify` writes) over every scenario's plant");
    s->add_option("--gains", a.gains, "Start from this gain file (default: the first scenario's gains, the paper's)");
    s->add_option("--params", a.params, "Gains to tune, comma-separated (any numeric key of the gain table)")
        ->capture_default_str();
    s->add_option("--bounds", a.bounds, "Narrow a gain's search range: KEY=LO:HI, inside the gain table's")
        ->take_all();
    s->add_option("--objective", a.objective, "Metric to minimise (suspd sim's JSON keys)")->capture_default_str();
    s->add_flag("--absolute", a.absolute, "Minimise the metric itself, not its ratio to passive's on each case");
    s->add_option("--constraint", a.constraints,
                  "METRIC<V, <=, >, >= on every case; V a number or `paper` (the paper gains' value there)")
        ->take_all();
    s->add_option("--mass", a.masses,
                  "Constant sprung masses in kg, comma-separated; `file`: the scenario's own mass law "
                  "(default: ms0 - mass_amp, ms0, ms0 + mass_amp)");
    auto* worst = s->add_flag("--worst", a.worst, "Minimise the worst case over the cases (default)");
    auto* mean = s->add_flag("--mean", a.mean, "Minimise the mean over the cases");
    worst->excludes(mean);
    s->add_option("--budget", a.budget, "Gain sets to evaluate (each one simulation per case)")->capture_default_str();
    s->add_option("--jobs", a.jobs, "Simulations side by side (default: the number of cores)");
    s->add_option("--seed", a.seed, "Seed of the global stage")->capture_default_str();
    s->add_option("--out", a.out, "Gain file to write")->capture_default_str();
    s->add_option("--sensors", a.sensors, "Sensor level of every case: ideal, bench or stress")->capture_default_str();
    s->add_option("--controller", a.controller, "Controller to tune: smc or smc-ndob")->capture_default_str();
    s->add_option("--set", a.sets, "Override one scenario value on every case: KEY=VALUE")->take_all();
    s->add_option("--global", a.global_fraction, "Share of the budget for the global stage (0: local only)")
        ->capture_default_str();
    s->add_flag("--json", a.json, "Print one JSON object instead of the report");
    return a;
}

namespace {

std::atomic<int> g_signals{0};

extern "C" void on_stop_signal(int) {
    if (g_signals.fetch_add(1) >= 1) {
        static const char msg[] = "\nsuspd tune: second signal, exiting now\n";
        (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
        ::_exit(130);
    }
    static const char msg[] = "\nsuspd tune: stopping after this evaluation (again to quit at once)\n";
    (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
}

// SIGINT/SIGTERM end the search (the best so far is written); a second one exits at once.
class StopSignals {
public:
    StopSignals() {
        struct sigaction sa {};
        sa.sa_handler = &on_stop_signal;
        sigemptyset(&sa.sa_mask);
        ::sigaction(SIGINT, &sa, &old_int_);
        ::sigaction(SIGTERM, &sa, &old_term_);
    }
    ~StopSignals() {
        ::sigaction(SIGINT, &old_int_, nullptr);
        ::sigaction(SIGTERM, &old_term_, nullptr);
    }
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

private:
    struct sigaction old_int_ {};
    struct sigaction old_term_ {};
};

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (start <= s.size()) {
        std::size_t end = s.find(sep, start);
        if (end == std::string::npos) end = s.size();
        std::string item = s.substr(start, end - start);
        while (!item.empty() && item.front() == ' ') item.erase(item.begin());
        while (!item.empty() && item.back() == ' ') item.pop_back();
        if (!item.empty()) out.push_back(item);
        start = end + 1;
    }
    return out;
}

tuning::TuneOptions options_from(const TuneArgs& a) {
    tuning::TuneOptions o;
    o.scenarios = split(a.scenarios, ',');
    o.plant_file = a.plant;
    o.gains_file = a.gains;
    o.params = split(a.params, ',');
    for (const auto& b : a.bounds)
        for (const auto& item : split(b, ',')) o.bounds.push_back(tuning::parse_bound(item));
    o.objective = a.objective;
    o.relative = !a.absolute;
    for (const auto& c : a.constraints) o.constraints.push_back(tuning::parse_constraint(c));
    for (const auto& m : split(a.masses, ',')) {
        if (m == "file") {
            o.masses.emplace_back(std::nullopt);
            continue;
        }
        char* end = nullptr;
        const double v = std::strtod(m.c_str(), &end);
        if (end == m.c_str() || *end != '\0' || !(v > 0.0))
            throw tuning::TuneError("--mass '" + m + "': expected a positive mass in kg (or `file`)");
        o.masses.emplace_back(v);
    }
    o.worst = !a.mean;
    o.budget = a.budget;
    o.jobs = a.jobs;
    o.seed = a.seed;
    o.sensors = a.sensors == "scenario" ? std::string() : a.sensors;
    if (!control::parse_controller_kind(a.controller.c_str(), o.controller))
        throw tuning::TuneError("--controller '" + a.controller + "': allowed: smc, smc-ndob");
    for (const auto& s : a.sets) o.sets.push_back(config::parse_override(s));
    o.global_fraction = a.global_fraction;
    return o;
}

// Writes the file whole or not at all; then reads it back through the loader the daemon
// uses, which must give these gains exactly.
void write_gains(const std::string& path, const std::string& text, const control::Gains& g) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        if (!f) throw std::runtime_error(path + ": cannot write (" + std::strerror(errno) + ")");
        f << text;
        f.flush();
        if (!f) throw std::runtime_error(path + ": write failed");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw std::runtime_error(path + ": " + ec.message());
    const control::Gains back = config::load_gains_file(path);
    for (const control::GainField& f : control::gain_fields())
        if (f.get(back) != f.get(g))
            throw std::runtime_error(path + ": reads back " + f.key + " differently: the file is wrong");
}

}  // namespace

int run_tune_command(const TuneArgs& a) {
    std::unique_ptr<tuning::Tuner> tuner;
    tuning::ProgressPrinter progress(stderr, ::isatty(STDERR_FILENO) != 0);
    try {
        tuning::TuneOptions o = options_from(a);
        o.stop_requested = [] { return g_signals.load() > 0; };
        o.progress = [&progress](const tuning::TuneProgress& p) { progress.update(p); };
        if (a.out.empty()) throw tuning::TuneError("--out: empty file name");
        tuner = std::make_unique<tuning::Tuner>(std::move(o));
    } catch (const tuning::TuneError& e) {
        std::fprintf(stderr, "suspd tune: %s\n", e.what());
        return kExitBadInput;
    } catch (const config::ConfigError& e) {
        std::fprintf(stderr, "suspd tune: %s\n", e.what());
        return kExitBadInput;
    }
    for (const auto& w : tuner->warnings()) std::fprintf(stderr, "suspd tune: warning: %s\n", w.c_str());
    const std::string cases = tuner->case_list();
    std::fprintf(stderr, "suspd tune: %zu cases (%s), %zu gains, budget %d, %u jobs\n",
                 static_cast<std::size_t>(std::count(cases.begin(), cases.end(), ',') + 1), cases.c_str(),
                 tuner->variables().size(), a.budget, tuner->jobs());

    tuning::TuneResult r;
    {
        StopSignals signals;
        try {
            r = tuner->run();
        } catch (const std::exception& e) {
            progress.finish();
            std::fprintf(stderr, "suspd tune: %s\n", e.what());
            return kExitRunFailed;
        }
        progress.finish();
    }
    if (r.interrupted)
        std::fprintf(stderr, "suspd tune: INTERRUPTED after %d of %d evaluations: the result is the best so far\n",
                     r.evaluations, r.budget);

    if (r.feasible) {
        try {
            const std::string comment =
                tuning::gains_comment(*tuner, r, tuning::process_command_line(), tuning::utc_now());
            write_gains(a.out, config::gains_file_text(r.gains, comment), r.gains);
            std::fprintf(stderr, "suspd tune: wrote %s (objective %.6g, start %.6g)\n", a.out.c_str(), r.objective,
                         r.start_objective);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "suspd tune: %s\n", e.what());
            return kExitRunFailed;
        }
    } else {
        std::fprintf(stderr,
                     "suspd tune: ******** NO FEASIBLE GAINS: no gain set evaluated meets every constraint on every "
                     "case; %s NOT written ********\n"
                     "suspd tune: the least infeasible: %s\n",
                     a.out.c_str(), config::gains_summary(r.gains).c_str());
    }

    std::vector<tuning::CaseReport> report;
    try {
        report = tuner->compare(r.gains, config::scenario_names());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "suspd tune: the comparison failed: %s\n", e.what());
    }
    if (a.json)
        std::cout << tuning::result_json(*tuner, r, report).dump() << "\n";
    else
        std::cout << tuning::report_text(*tuner, r, report);
    return r.feasible ? kExitOk : kExitRunFailed;
}

}  // namespace suspd::daemon
