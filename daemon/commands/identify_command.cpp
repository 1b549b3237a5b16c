// `suspd identify REC… [--params ms0,cs,kin,…] [--holdout REC] [--out plant.yaml] [--json]`:
// fit the bench's plant parameters to recordings (docs/identify.md).
#include "identify_command.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "suspd/config/error.hpp"
#include "suspd/config/plant_file.hpp"
#include "suspd/tuning/identify.hpp"
#include "suspd/tuning/tune_args.hpp"

namespace suspd::daemon {

struct IdentifyArgs {
    std::vector<std::string> recordings;
    std::string params = "ms0,cs,kin";
    std::string holdout;
    std::string out;
    std::string plant;
    bool json = false;
    double settle = -1.0;
    double plant_rate = 0.0;
    double ac_corner = -1.0;
    std::string init;
    double from = 0.0, to = 0.0;
    int max_evals = 400;
    int global_evals = 0;
    double range_factor = 4.0;
    std::vector<std::string> ranges;
    long seed = 1;
    unsigned threads = 0;
};

IdentifyArgs& add_identify_command(CLI::App& app) {
    static IdentifyArgs a;
    CLI::App* s = app.add_subcommand(
        "identify", "Fit the bench's plant parameters to recordings (open-loop output-error fit, writes a plant file)");
    s->add_option("recordings", a.recordings, "Recordings to fit (suspd run/sim --record)")->required();
    s->add_option("--params", a.params, "Comma-separated plant keys to fit (bench properties: ms0, cs, kin, tau_v, ...)")
        ->capture_default_str();
    s->add_option("--holdout", a.holdout, "A recording not fitted, on which the fit is checked");
    s->add_option("--out", a.out, "Write the identified plant file here (suspd sim/tune --plant, plant_file:)");
    s->add_option("--plant", a.plant, "Plant file as the prior and starting point (default: Table 1)");
    s->add_flag("--json", a.json, "Print one JSON object");
    s->add_option("--settle", a.settle, "Seconds excluded from the objective after the start (default 0 from rest, 0.2 otherwise)");
    s->add_option("--from", a.from, "Compare from this many seconds after the first tick");
    s->add_option("--to", a.to, "Use the recording up to this many seconds after the first tick");
    s->add_option("--init", a.init, "Initial state: rest (equilibrium) or measured (default: rest when the recording starts with the loop)");
    s->add_option("--plant-rate", a.plant_rate, "RK4 rate of the open-loop simulation in Hz (default: the scenario's, else 10000)");
    s->add_option("--ac-corner", a.ac_corner, "Accelerometer AC-coupling corner in Hz (default: the scenario's, or 0.5 for a bench recording)");
    s->add_option("--max-evals", a.max_evals, "Evaluations of the local stage (LN_BOBYQA)")->capture_default_str();
    s->add_option("--global", a.global_evals, "Evaluations of a global stage (GN_CRS2_LM) before the local one (default 0: none)");
    s->add_option("--range-factor", a.range_factor, "Search [prior/F, prior*F] for a positive prior")->capture_default_str();
    s->add_option("--range", a.ranges, "Search range of one parameter: KEY=LO:HI");
    s->add_option("--seed", a.seed, "NLopt's random seed (the global stage)")->capture_default_str();
    s->add_option("--threads", a.threads, "Simulations in parallel (default: the cores)");
    return a;
}

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::string cur;
    std::istringstream in(s);
    while (std::getline(in, cur, sep)) {
        const auto b = cur.find_first_not_of(" \t");
        const auto e = cur.find_last_not_of(" \t");
        if (b != std::string::npos) out.push_back(cur.substr(b, e - b + 1));
    }
    return out;
}

}  // namespace

int run_identify_command(const IdentifyArgs& a) {
    std::vector<tuning::IdentifyData> recs;
    std::optional<tuning::IdentifyData> holdout;
    tuning::IdentifyOptions opt;
    try {
        opt.params = split(a.params, ',');
        if (!(a.range_factor > 1.0)) throw tuning::IdentifyInputError("--range-factor must be above 1");
        if (a.max_evals < 1 || a.global_evals < 0) throw tuning::IdentifyInputError("--max-evals must be positive and --global not negative");
        if (a.seed < 0) throw tuning::IdentifyInputError("--seed must not be negative");
        opt.max_evals = a.max_evals;
        opt.global_evals = a.global_evals;
        opt.range_factor = a.range_factor;
        opt.seed = static_cast<std::uint64_t>(a.seed);
        opt.threads = a.threads;
        for (const std::string& r : a.ranges) {
            try {
                const tuning::GainBound b = tuning::parse_bound(r, "--range");  // KEY=LO:HI, as tune's --bounds
                opt.ranges.push_back({b.key, b.lo, b.hi});
            } catch (const tuning::TuneError& e) {
                throw tuning::IdentifyInputError(e.what());
            }
        }
        if (!a.plant.empty()) {
            const config::PlantValues pv = config::load_plant_file(a.plant);
            config::apply_plant_values(pv, opt.prior);
            opt.prior_source = a.plant;
            for (const auto& [k, v] : pv.values) opt.prior_keys.push_back(k);
            sim::validate_plant_params(opt.prior);
        }
        tuning::LoadOptions lo;
        lo.settle_s = a.settle;
        lo.plant_rate_hz = a.plant_rate;
        lo.ac_corner_hz = a.ac_corner;
        lo.init = a.init;
        lo.t_from = a.from;
        lo.t_to = a.to;
        if (a.to != 0.0 && !(a.to > a.from)) throw tuning::IdentifyInputError("--to must be after --from");
        for (const std::string& f : a.recordings) recs.push_back(tuning::load_identify_data(f, lo));
        if (!a.holdout.empty()) holdout = tuning::load_identify_data(a.holdout, lo);
        if (!a.out.empty() && std::filesystem::is_directory(a.out))
            throw tuning::IdentifyInputError("--out " + a.out + ": is a directory");
    } catch (const tuning::IdentifyInputError& e) {
        std::fprintf(stderr, "suspd identify: %s\n", e.what());
        return kExitBadInput;
    } catch (const config::ConfigError& e) {
        std::fprintf(stderr, "suspd identify: %s\n", e.what());
        return kExitBadInput;
    } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "suspd identify: --plant %s: %s\n", a.plant.c_str(), e.what());
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "suspd identify: %s\n", e.what());
        return kExitBadInput;
    }

    tuning::IdentifyResult res;
    try {
        res = tuning::identify(recs, holdout ? &*holdout : nullptr, opt);
    } catch (const tuning::IdentifyInputError& e) {
        std::fprintf(stderr, "suspd identify: %s\n", e.what());
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "suspd identify: %s\n", e.what());
        return kExitRunFailed;
    }

    if (a.json) std::cout << tuning::identify_json(res, recs) << "\n";
    else std::cout << tuning::identify_text(res, recs);
    if (!res.ok) {
        std::fprintf(stderr, "suspd identify: %s\n", res.failure.c_str());
        return kExitRunFailed;
    }
    if (!a.out.empty()) {
        // The fitted keys (the unidentifiable ones at their prior), and what the prior file set.
        std::vector<std::string> keys = opt.prior_keys;
        for (const auto& e : res.params)
            if (std::find(keys.begin(), keys.end(), e.key) == keys.end()) keys.push_back(e.key);
        const std::string text = config::plant_file_text(res.plant, keys, tuning::identify_plant_comment(res, recs));
        const std::string tmp = a.out + ".tmp";
        {
            std::ofstream f(tmp, std::ios::trunc);
            f << text;
            f.close();
            if (!f) {
                std::fprintf(stderr, "suspd identify: --out %s: cannot write\n", a.out.c_str());
                return kExitBadInput;
            }
        }
        std::error_code ec;
        std::filesystem::rename(tmp, a.out, ec);
        if (ec) {
            std::filesystem::remove(tmp, ec);
            std::fprintf(stderr, "suspd identify: --out %s: %s\n", a.out.c_str(), ec.message().c_str());
            return kExitBadInput;
        }
        if (!a.json) std::printf("wrote %s\n", a.out.c_str());
    }
    return kExitOk;
}

}  // namespace suspd::daemon
