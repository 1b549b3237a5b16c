// What `suspd tune` prints and writes: the comparison table, the JSON object, the gain
// file's comment header, and the progress line (docs/tune.md).
#pragma once
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "suspd/tuning/tune.hpp"

namespace suspd::tuning {

// The gains (paper vs tuned, with the searched ranges) and, per case, the simulation
// command's metrics for passive, the paper's gains and the tuned gains with the changes.
std::string report_text(const Tuner& tuner, const TuneResult& result, const std::vector<CaseReport>& report);

// {"gains", "paper_gains", "objective", "start_objective", "feasible", "evaluations",
//  "budget", "interrupted", "stop_reason", "algorithm", "nlopt", "seconds", "cases", "report"}.
nlohmann::ordered_json result_json(const Tuner& tuner, const TuneResult& result,
                                   const std::vector<CaseReport>& report);

// The gain file's comment: how the gains were found (command line, cases, objective,
// constraints, budget, seed, jobs, algorithm, NLopt version, best objective, date).
std::string gains_comment(const Tuner& tuner, const TuneResult& result, const std::string& command_line,
                          const std::string& date);

// This process's command line, arguments quoted where the shell needs it.
std::string process_command_line();
// The current UTC time as ISO 8601, e.g. "2025-03-01T12:00:00Z".
std::string utc_now();

// The progress of a search on stderr: one line rewritten with '\r' on a terminal (at most
// ten times a second), else a log line every `log_interval_s`.
class ProgressPrinter {
public:
    ProgressPrinter(std::FILE* out, bool terminal, double log_interval_s = 5.0);
    void update(const TuneProgress& p);
    // Ends the line (terminal) or logs the last state.
    void finish();

private:
    std::FILE* out_;
    bool terminal_;
    double interval_;
    bool shown_ = false;
    std::size_t width_ = 0;
    TuneProgress last_{};
    std::chrono::steady_clock::time_point last_print_{};
};

// "1 m 05 s", "12.3 s".
std::string format_duration(double seconds);

}  // namespace suspd::tuning
