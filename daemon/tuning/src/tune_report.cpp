// `suspd tune`'s output (tune_report.hpp).
#include "suspd/tuning/tune_report.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iterator>
#include <string_view>

#include "suspd/config/gains_text.hpp"
#include "suspd/control/gain_table.hpp"
#include "suspd/tuning/nlopt_version.hpp"

namespace suspd::tuning {

namespace {

struct Row {
    const char* key;
    const char* label;
    const char* fmt;
};
// `suspd sim`'s rows, labels and formats.
constexpr Row kRows[] = {
    {"peak_acc", "peak_acc [m/s^2]", "%12.4f"},   {"rms_acc", "rms_acc [m/s^2]", "%12.4f"},
    {"rms_acc_w", "rms_acc_w [m/s^2]", "%12.4f"}, {"peak_x1", "peak_x1 [m]", "%12.5f"},
    {"peak_rsd", "peak_rsd [-]", "%12.4f"},       {"peak_rtf", "peak_rtf [-]", "%12.4f"},
    {"sat_frac", "sat_frac [-]", "%12.4f"},       {"liftoff_frac", "liftoff_frac [-]", "%12.4f"},
    {"crest_factor", "crest_factor [-]", "%12.3f"}, {"mtvv", "mtvv [m/s^2]", "%12.4f"},
    {"vdv", "vdv [m/s^1.75]", "%12.4f"},
};

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

// "%+.1f%%" of b against a, "-" when a is 0.
std::string change(double a, double b, int width) {
    char buf[64];
    if (a != 0.0 && std::isfinite(a) && std::isfinite(b))
        std::snprintf(buf, sizeof buf, "%*.1f%%", width - 1, 100.0 * (b - a) / a);
    else
        std::snprintf(buf, sizeof buf, "%*s", width, "-");
    return buf;
}

std::string objective_text(const TuneOptions& o) {
    std::string s = o.worst ? "worst case" : "mean";
    s += " over the cases of " + o.objective;
    if (o.relative) s += " / passive's on the same case";
    return s;
}

std::string masses_text(const TuneOptions& o) {
    if (o.masses.empty()) return "each scenario's ms0 - mass_amp, ms0, ms0 + mass_amp (constant)";
    std::string s;
    for (const auto& m : o.masses) s += (s.empty() ? "" : ", ") + (m ? config::number_text(*m) + " kg" : std::string("as file"));
    return s;
}

std::string constraints_text(const TuneOptions& o) {
    if (o.constraints.empty()) return "none";
    std::string s;
    for (const auto& c : o.constraints) s += (s.empty() ? "" : ", ") + c.text;
    return s + " (on every case)";
}

std::string join(const std::vector<std::string>& v, const char* sep) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
    return s;
}

nlohmann::ordered_json metrics_json(const control::Metrics& m) {
    nlohmann::ordered_json j;
    for (const auto& k : metric_keys()) j[k] = metric_value(m, k);
    return j;
}

nlohmann::ordered_json gains_json(const control::Gains& g) {
    nlohmann::ordered_json j;
    for (const control::GainField& f : control::gain_fields()) {
        const double v = f.get(g);
        switch (f.type) {
            case control::GainType::Number: j[f.key] = v; break;
            case control::GainType::Flag: j[f.key] = v != 0.0; break;
            case control::GainType::Choice: j[f.key] = f.choices[static_cast<std::size_t>(v)]; break;
        }
    }
    return j;
}

nlohmann::ordered_json case_json(const CaseReport& c) {
    nlohmann::ordered_json j;
    j["scenario"] = c.scenario;
    j["mass"] = c.mass;
    j["mass_kg"] = c.mass_kg ? nlohmann::ordered_json(*c.mass_kg) : nlohmann::ordered_json(nullptr);
    j["tuned_on"] = c.tuned_on;
    j["objective"] = c.objective;
    j["paper_objective"] = c.paper_objective;
    j["feasible"] = c.feasible;
    j["passive"] = metrics_json(c.passive);
    j["paper"] = metrics_json(c.paper);
    j["tuned"] = metrics_json(c.tuned);
    nlohmann::ordered_json ch;
    for (const auto& k : metric_keys()) {
        const double a = metric_value(c.paper, k), b = metric_value(c.tuned, k);
        ch[k] = a != 0.0 ? nlohmann::ordered_json(100.0 * (b - a) / a) : nlohmann::ordered_json(nullptr);
    }
    j["tuned_vs_paper_pct"] = ch;
    if (!c.paper_failure.empty()) j["paper_failure"] = c.paper_failure;
    if (!c.tuned_failure.empty()) j["tuned_failure"] = c.tuned_failure;
    return j;
}

}  // namespace

std::string format_duration(double s) {
    char buf[48];
    if (!std::isfinite(s) || s < 0) return "?";
    if (s < 60.0)
        std::snprintf(buf, sizeof buf, "%.1f s", s);
    else if (s < 3600.0)
        std::snprintf(buf, sizeof buf, "%d min %02d s", static_cast<int>(s / 60), static_cast<int>(s) % 60);
    else
        std::snprintf(buf, sizeof buf, "%d h %02d min", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
    return buf;
}

std::string report_text(const Tuner& tuner, const TuneResult& r, const std::vector<CaseReport>& report) {
    const TuneOptions& o = tuner.options();
    const char* ctl = control::to_string(o.controller);
    std::string s;
    s += "tuned " + std::string(ctl) + " on " + std::to_string(r.cases.size()) + " cases (" + tuner.case_list() +
         "), sensors " + (o.sensors.empty() ? std::string("as each scenario") : o.sensors) + "\n";
    s += "objective: " + objective_text(o) + "\n";
    s += "constraints: " + constraints_text(o) + "\n";
    s += "search: " + std::to_string(r.evaluations) + " of " + std::to_string(r.budget) + " gain sets (" +
         r.stop_reason + "), " + r.algorithm + ", NLopt " + nlopt_version() + ", seed " + std::to_string(o.seed) +
         ", jobs " + std::to_string(tuner.jobs()) + ", " + format_duration(r.seconds) + "\n\n";

    char line[256];
    std::snprintf(line, sizeof line, "%-20s%14s%14s   %s\n", "gain", "paper", "tuned", "searched");
    s += line;
    for (const Variable& v : tuner.variables()) {
        const control::GainField* f = control::find_gain_field(v.name);
        const double a = f->get(r.start), b = f->get(r.gains);
        std::snprintf(line, sizeof line, "%-20s%14.6g%14.6g   [%g, %g] %s%s%s\n", v.name.c_str(), a, b, v.lo, v.hi,
                      f->unit, v.log ? ", log scale" : "", a != b ? "" : " (unchanged)");
        s += line;
    }
    std::snprintf(line, sizeof line, "%-20s%14.6g%14.6g   %s\n", "objective", r.start_objective, r.objective,
                  change(r.start_objective, r.objective, 8).c_str());
    s += line;
    s += std::string(r.feasible ? "the tuned gains meet every constraint on every tuning case\n"
                                : "THE TUNED GAINS DO NOT MEET THE CONSTRAINTS ON EVERY TUNING CASE\n");

    for (const CaseReport& c : report) {
        s += "\n" + c.scenario + ", " + c.mass + (c.tuned_on ? " (tuning case)" : " (not tuned on)");
        std::snprintf(line, sizeof line, ": objective paper %.4f, tuned %.4f%s\n", c.paper_objective, c.objective,
                      c.tuned_on && !c.feasible ? "  -- CONSTRAINT NOT MET" : "");
        s += line;
        std::snprintf(line, sizeof line, "%-20s%12s%12s%12s%15s%15s%15s\n", "measure", "passive", "paper", "tuned",
                      "paper vs pass.", "tuned vs pass.", "tuned vs paper");
        s += line;
        for (const Row& row : kRows) {
            const double p = metric_value(c.passive, row.key), a = metric_value(c.paper, row.key),
                         b = metric_value(c.tuned, row.key);
            std::snprintf(line, sizeof line, "%-20s", row.label);
            s += line;
            s += fmt(row.fmt, p) + fmt(row.fmt, a) + fmt(row.fmt, b) + change(p, a, 15) + change(p, b, 15) +
                 change(a, b, 15) + "\n";
        }
        if (!c.paper_failure.empty()) s += "paper gains: " + c.paper_failure + "\n";
        if (!c.tuned_failure.empty()) s += "tuned gains: " + c.tuned_failure + "\n";
    }
    return s;
}

nlohmann::ordered_json result_json(const Tuner& tuner, const TuneResult& r, const std::vector<CaseReport>& report) {
    const TuneOptions& o = tuner.options();
    nlohmann::ordered_json j;
    j["gains"] = gains_json(r.gains);
    j["paper_gains"] = gains_json(r.start);
    j["params"] = r.params;
    j["objective"] = r.objective;
    j["start_objective"] = r.start_objective;
    j["objective_definition"] = objective_text(o);
    nlohmann::ordered_json cons = nlohmann::ordered_json::array();
    for (const auto& c : o.constraints) cons.push_back(c.text);
    j["constraints"] = cons;
    j["feasible"] = r.feasible;
    j["evaluations"] = r.evaluations;
    j["budget"] = r.budget;
    j["interrupted"] = r.interrupted;
    j["stop_reason"] = r.stop_reason;
    j["algorithm"] = r.algorithm;
    j["nlopt"] = nlopt_version();
    j["seed"] = o.seed;
    j["jobs"] = tuner.jobs();
    j["controller"] = control::to_string(o.controller);
    j["sensors"] = o.sensors.empty() ? std::string("scenario") : o.sensors;
    j["seconds"] = r.seconds;
    nlohmann::ordered_json cases = nlohmann::ordered_json::array();
    for (const auto& c : r.cases) cases.push_back(case_json(c));
    j["cases"] = cases;
    nlohmann::ordered_json rep = nlohmann::ordered_json::array();
    for (const auto& c : report) rep.push_back(case_json(c));
    j["report"] = rep;
    j["warnings"] = tuner.warnings();
    return j;
}

std::string gains_comment(const Tuner& tuner, const TuneResult& r, const std::string& command_line,
                          const std::string& date) {
    const TuneOptions& o = tuner.options();
    std::string s;
    s += "Gains found by `suspd tune` (docs/tune.md) on " + date + "\n";
    s += "command: " + command_line + "\n";
    s += "scenarios: " + join(o.scenarios, ", ") + (o.plant_file.empty() ? "" : "; plant file " + o.plant_file) + "\n";
    s += "masses: " + masses_text(o) + "; design model at the nominal mass\n";
    s += "cases: " + tuner.case_list() + "\n";
    s += "controller: " + std::string(control::to_string(o.controller)) + ", sensors " +
         (o.sensors.empty() ? std::string("as each scenario") : o.sensors) + "\n";
    s += "objective: " + objective_text(o) + "\n";
    s += "constraints: " + constraints_text(o) + "\n";
    std::string params;
    for (const Variable& v : tuner.variables())
        params += (params.empty() ? "" : ", ") + v.name + " in [" + config::number_text(v.lo) + ", " + config::number_text(v.hi) + "]" +
                  (v.log ? " log" : "");
    s += "params: " + params + "\n";
    s += "budget: " + std::to_string(r.budget) + " gain sets, " + std::to_string(r.evaluations) + " evaluated (" +
         r.stop_reason + "), seed " + std::to_string(o.seed) + ", jobs " + std::to_string(tuner.jobs()) + "\n";
    s += "algorithm: NLopt " + nlopt_version() + " " + r.algorithm + "\n";
    char buf[160];
    std::snprintf(buf, sizeof buf, "best objective: %.6g (start %.6g, %s)", r.objective, r.start_objective,
                  change(r.start_objective, r.objective, 1).c_str());
    s += buf;
    s += r.interrupted ? "\nINTERRUPTED: the best feasible gains found before the stop\n" : "\n";
    for (const auto& w : tuner.warnings()) s += "warning: " + w + "\n";
    if (!s.empty() && s.back() == '\n') s.pop_back();
    return s;
}

std::string process_command_line() {
    std::ifstream f("/proc/self/cmdline", std::ios::binary);
    std::string raw((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::string out;
    std::size_t start = 0;
    bool first = true;
    while (start < raw.size()) {
        std::size_t end = raw.find('\0', start);
        if (end == std::string::npos) end = raw.size();
        std::string arg = raw.substr(start, end - start);
        start = end + 1;
        if (first) {  // the program by its name only: the file must not name this machine's paths
            const auto slash = arg.rfind('/');
            if (slash != std::string::npos) arg = arg.substr(slash + 1);
            first = false;
        }
        bool plain = !arg.empty();
        for (char c : arg)
            plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || std::string_view("-_.,=:/+@%").find(c) !=
                                                                                 std::string_view::npos);
        if (!plain) {
            std::string q = "'";
            for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
            arg = q + "'";
        }
        out += (out.empty() ? "" : " ") + arg;
    }
    return out.empty() ? "suspd tune" : out;
}

std::string utc_now() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

ProgressPrinter::ProgressPrinter(std::FILE* out, bool terminal, double log_interval_s)
    : out_(out), terminal_(terminal), interval_(log_interval_s) {}

void ProgressPrinter::update(const TuneProgress& p) {
    last_ = p;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_print_).count();
    const bool end = p.evaluations >= p.budget;
    if (shown_ && !end && since < (terminal_ ? 0.1 : interval_)) return;
    last_print_ = now;
    shown_ = true;
    char buf[256];
    std::snprintf(buf, sizeof buf, "tune: %d/%d evaluations (%s), best %s %.5g, elapsed %s, ETA %s", p.evaluations,
                  p.budget, p.stage, p.feasible ? "objective" : "violation (none feasible yet)", p.best,
                  format_duration(p.elapsed_s).c_str(), format_duration(p.eta_s).c_str());
    std::string line = buf;
    if (terminal_) {
        const std::size_t w = line.size();
        if (line.size() < width_) line.append(width_ - line.size(), ' ');
        width_ = w;
        std::fprintf(out_, "\r%s", line.c_str());
    } else {
        std::fprintf(out_, "%s\n", line.c_str());
    }
    std::fflush(out_);
}

void ProgressPrinter::finish() {
    if (!shown_) return;
    if (terminal_) std::fprintf(out_, "\n");
    std::fflush(out_);
}

}  // namespace suspd::tuning
