// `suspd identify`: the result as JSON, as a table and as a plant file's comment header.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "suspd/tuning/identify.hpp"
#include "suspd/tuning/nlopt_version.hpp"

namespace suspd::tuning {
namespace {

nlohmann::ordered_json num(double v) {
    if (!std::isfinite(v)) return nullptr;
    return v;
}

nlohmann::ordered_json signal_json(const SignalFit& f) { return {{"nrmse", num(f.nrmse)}, {"vaf", num(f.vaf)}}; }

nlohmann::ordered_json fit_json(const FitFigures& f) {
    return {{"x1", signal_json(f.x1)}, {"x3", signal_json(f.x3)}, {"acc", signal_json(f.acc)}};
}

std::string g(double v, const char* f = "%.4g") {
    if (!std::isfinite(v)) return "-";
    char b[48];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

std::string fit_line(const FitFigures& f) {
    return "x1 " + g(f.x1.nrmse, "%.3g") + " / " + g(f.x1.vaf, "%.4f") + " %, x3 " + g(f.x3.nrmse, "%.3g") + " / " +
           g(f.x3.vaf, "%.4f") + " %, acc " + g(f.acc.nrmse, "%.3g") + " / " + g(f.acc.vaf, "%.4f") + " %";
}

}  // namespace

std::string identify_json(const IdentifyResult& r, const std::vector<IdentifyData>& recs) {
    nlohmann::ordered_json j;
    nlohmann::ordered_json ps = nlohmann::ordered_json::object();
    nlohmann::ordered_json un = nlohmann::ordered_json::array();
    for (const ParamEstimate& e : r.params) {
        nlohmann::ordered_json p;
        p["value"] = num(e.value);
        p["uncertainty"] = e.identifiable ? num(e.uncertainty) : nlohmann::ordered_json(nullptr);
        p["unit"] = e.unit;
        p["prior"] = num(e.prior);
        p["identifiable"] = e.identifiable;
        p["search"] = {num(e.search_lo), num(e.search_hi)};
        if (e.at_bound) p["at_bound"] = true;
        if (!e.identifiable) {
            p["reason"] = e.reason;
            un.push_back({{"param", e.key}, {"reason", e.reason}});
        }
        ps[e.key] = p;
    }
    j["params"] = ps;
    j["fit"] = fit_json(r.fit);
    j["holdout"] = r.holdout ? fit_json(*r.holdout) : nlohmann::ordered_json(nullptr);
    if (r.holdout) j["holdout_file"] = r.holdout_file;
    j["unidentifiable"] = un;
    j["ok"] = r.ok;
    if (!r.ok) j["error"] = r.failure;
    j["prior_fit"] = fit_json(r.prior_fit);
    nlohmann::ordered_json rs = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < r.per_recording.size(); ++i) {
        nlohmann::ordered_json x;
        x["file"] = r.per_recording[i].file;
        if (i < recs.size()) {
            x["origin"] = recs[i].origin;
            x["controller"] = recs[i].controller;
            x["seconds"] = recs[i].t.empty() ? 0.0 : recs[i].t.back();
            x["notes"] = recs[i].notes;
        }
        x["fit"] = fit_json(r.per_recording[i].fit);
        rs.push_back(x);
    }
    j["recordings"] = rs;
    j["cost"] = num(r.cost);
    j["prior_cost"] = num(r.prior_cost);
    j["evaluations"] = r.evaluations;
    j["optimiser"] = r.optimiser;
    j["nlopt_version"] = nlopt_version();
    j["uncertainty_method"] = r.uncertainty_method;
    j["wall_seconds"] = r.wall_s;
    j["warnings"] = r.warnings;
    return j.dump();
}

std::string identify_plant_comment(const IdentifyResult& r, const std::vector<IdentifyData>& recs) {
    std::string c = "Plant parameters identified by `suspd identify` (output-error fit, docs/identify.md).\n";
    c += "Recordings:";
    for (const IdentifyData& d : recs) c += " " + d.file;
    c += "\n";
    if (r.holdout) c += "Hold-out: " + r.holdout_file + "\n";
    c += "Optimiser: NLopt " + nlopt_version() + " " + r.optimiser + ", " + std::to_string(r.evaluations) +
         " evaluations, on normalised parameters (log-scaled where positive)\n";
    c += "Uncertainty (1 sigma): Gauss-Newton covariance from a finite-difference Jacobian of the residuals\n";
    for (const ParamEstimate& e : r.params) {
        if (e.identifiable)
            c += "  " + e.key + " = " + g(e.value, "%.6g") + " +- " + g(e.uncertainty, "%.3g") + " " + e.unit +
                 " (prior " + g(e.prior, "%.6g") + ")\n";
        else
            c += "  " + e.key + " = " + g(e.value, "%.6g") + " " + e.unit + ": NOT identified, left at its prior (" +
                 e.reason + ")\n";
    }
    c += "Fit (NRMSE / VAF): " + fit_line(r.fit) + "\n";
    if (r.holdout) c += "Hold-out (NRMSE / VAF): " + fit_line(*r.holdout) + "\n";
    c += "Prior's fit (NRMSE / VAF): " + fit_line(r.prior_fit);
    return c;
}

std::string identify_text(const IdentifyResult& r, const std::vector<IdentifyData>& recs) {
    std::string s;
    for (const IdentifyData& d : recs) {
        s += "recording " + d.file + ": origin " + d.origin + ", controller " + d.controller + ", " +
             g(d.t.empty() ? 0.0 : d.t.back(), "%.2f") + " s at " + g(d.rate_hz, "%.0f") + " Hz\n";
        for (const auto& n : d.notes) s += "  note: " + n + "\n";
    }
    s += "\nparameter        value      uncertainty  unit    prior      search\n";
    for (const ParamEstimate& e : r.params) {
        char b[256];
        std::snprintf(b, sizeof b, "%-12s %12s %12s  %-7s %10s  [%s, %s]%s\n", e.key.c_str(), g(e.value, "%.6g").c_str(),
                      e.identifiable ? g(e.uncertainty, "%.3g").c_str() : "-", e.unit.c_str(), g(e.prior, "%.6g").c_str(),
                      g(e.search_lo).c_str(), g(e.search_hi).c_str(), e.at_bound ? " (at bound)" : "");
        s += b;
        if (!e.identifiable) s += "    not identified, left at its prior: " + e.reason + "\n";
    }
    s += "\nfit (NRMSE / VAF):      " + fit_line(r.fit) + "\n";
    s += "prior (NRMSE / VAF):    " + fit_line(r.prior_fit) + "\n";
    if (r.holdout) s += "hold-out (NRMSE / VAF): " + fit_line(*r.holdout) + "  (" + r.holdout_file + ")\n";
    s += "\n" + std::to_string(r.evaluations) + " evaluations (NLopt " + nlopt_version() + " " + r.optimiser + "), " +
         g(r.wall_s, "%.2f") + " s; uncertainty: " + r.uncertainty_method + "\n";
    for (const auto& w : r.warnings) s += "warning: " + w + "\n";
    if (!r.ok) s += "error: " + r.failure + "\n";
    return s;
}

}  // namespace suspd::tuning
