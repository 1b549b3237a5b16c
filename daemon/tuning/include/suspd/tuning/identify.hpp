// `suspd identify`: fit the bench's plant parameters to recordings by driving the simulated
// bench open-loop with each recording's own inputs (measured road plate, written valve
// voltage) and matching its measured chassis and wheel positions and chassis acceleration
// through the same sensor model (docs/identify.md).
#pragma once
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "suspd/sim/plant.hpp"

namespace suspd::tuning {

// Bad input: not a recording, an unknown parameter key, an unreadable file (exit 2).
struct IdentifyInputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};
// The fit could not be made (nothing excited, the simulation diverged, NLopt failed: exit 3).
struct IdentifyFitError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// The accelerometer chain as sim/sensors.hpp models it (AC coupling, bias, clipping).
struct AccelModel {
    double corner_hz = 0.0;   // first-order high-pass (0: DC-coupled)
    double bias = 0.0;        // m/s^2 before the coupling (so it decays)
    double range = 1.0e300;   // m/s^2, clipped beyond
};

// One recording, ready to be simulated: the inputs and measurements of its ticks in file
// order, times from its first tick.
struct IdentifyData {
    std::string file;
    std::string origin;          // "sim" | "run"
    std::string backend;         // "sim" | "comedi" | "replay"
    std::string controller;      // selected at start
    double rate_hz = 0.0;        // the loop's
    double plant_rate_hz = 10000.0;  // the RK4 rate the open-loop simulation integrates at
    std::vector<std::int64_t> t_ns;   // from the first tick
    std::vector<double> t;            // s, the same
    std::vector<double> zr;      // x_road (m)
    std::vector<double> u;       // u_out (V): applies over [t_k, t_k+1]
    std::vector<double> x1, x3, acc;  // x_chassis, x_wheel (m), acc (m/s^2): measured
    std::vector<std::uint8_t> use;    // 1: the tick counts in the objective
    // The recording's run conditions that are not bench properties (mass_amp, mass_omega,
    // d1_amp, d1_freq, mass_weight, u0, u_min, u_max, g): laid over the prior per recording.
    sim::PlantParams conditions{};
    AccelModel accel{};
    bool init_rest = true;       // the plant starts at equilibrium at the first tick
    sim::PlantState init{};      // else this state (positions measured, velocities by differences)
    double acc0 = 0.0;           // else the accelerometer's output at the first tick (mean of a few)
    double settle_s = 0.0;       // excluded from the objective after the start
    std::size_t zero_window = 0; // origin run from tick 0: ticks not yet zeroed (excluded, and
                                 // the simulated outputs are zeroed over them as the daemon did)
    std::uint64_t missed_slots = 0, missing_ticks = 0;
    std::vector<std::string> notes;  // what was assumed about this recording
};

struct LoadOptions {
    double settle_s = -1.0;          // < 0: the default (0 from rest, 0.2 s from a measured state)
    double plant_rate_hz = 0.0;      // 0: the recording's scenario's, else 10 kHz
    double ac_corner_hz = -1.0;      // < 0: the scenario's (sim) or 0.5 Hz (a bench recording)
    std::string init;                // "", "rest" or "measured"
    double t_from = 0.0, t_to = 0.0; // s from the first tick; t_to 0: to the end
};

// Reads a recording. Throws IdentifyInputError naming the file and the cause.
IdentifyData load_identify_data(const std::string& path, const LoadOptions& opt = {});

// ---- Open-loop simulation of one recording (open_loop_sim.cpp)
struct SimulatedSignals {
    std::vector<double> x1, x3, acc;  // per tick, as the sensors would report them
};
// Simulates the recording with plant p (bench values) over its conditions. False (with
// *why) when the plant refuses the parameters or goes non-finite. \note No allocation per
// step; `out` is resized once.
bool simulate_open_loop(const IdentifyData& d, const sim::PlantParams& bench, SimulatedSignals& out,
                        std::string* why = nullptr);
// The plant a recording runs with: `bench` with the recording's conditions laid over it.
sim::PlantParams plant_for(const IdentifyData& d, const sim::PlantParams& bench);

// ---- Fit figures
struct SignalFit {
    double nrmse = 0.0;  // rms(measured - simulated) / std(measured)
    double vaf = 0.0;    // %, 100 (1 - var(measured - simulated) / var(measured))
    std::size_t n = 0;
};
struct FitFigures {
    SignalFit x1, x3, acc;
};
// Over the ticks that count (use) of each recording, pooled. Throws IdentifyFitError when
// a simulation fails.
FitFigures fit_figures(const std::vector<const IdentifyData*>& recs, const sim::PlantParams& bench);

// ---- The fit (identify_fit.cpp)
struct IdentifyOptions {
    std::vector<std::string> params{"ms0", "cs", "kin"};  // plant_table keys, bench = true
    sim::PlantParams prior{};          // Table 1, or a plant file over it
    std::string prior_source = "Table 1 defaults";
    double range_factor = 4.0;         // search [prior/f, prior*f] (log-scaled) for a positive prior
    int max_evals = 400;               // local stage
    int global_evals = 0;              // > 0: a global stage (GN_CRS2_LM) of this many first
    double xtol_rel = 1e-5;            // on the normalised parameters
    std::uint64_t seed = 1;            // nlopt::srand
    double max_rel_uncertainty = 0.5;  // above: unidentifiable
    unsigned threads = 0;              // simulations run in parallel (0: cores)
    // Search ranges replacing the default ones: key, lo, hi.
    struct Range {
        std::string key;
        double lo = 0.0, hi = 0.0;
    };
    std::vector<Range> ranges;
    std::vector<std::string> prior_keys;   // keys the prior file set (written back to the plant file)
};

struct ParamEstimate {
    std::string key, unit;
    double value = 0.0;         // fitted, or the prior when not identifiable
    double uncertainty = 0.0;   // 1 sigma (NaN when not identifiable)
    double prior = 0.0;
    double search_lo = 0.0, search_hi = 0.0;
    bool identifiable = true;
    bool at_bound = false;      // the fit ended at its search bound
    std::string reason;         // why not identifiable
};

struct RecordingFit {
    std::string file;
    FitFigures fit;
};

struct IdentifyResult {
    std::vector<ParamEstimate> params;
    sim::PlantParams plant{};         // the prior with the fitted values
    FitFigures fit{};                 // pooled over the fitting recordings
    FitFigures prior_fit{};           // the prior's, for comparison
    std::vector<RecordingFit> per_recording;
    std::optional<FitFigures> holdout;
    std::string holdout_file;
    double cost = 0.0, prior_cost = 0.0;
    int evaluations = 0;
    double wall_s = 0.0;
    std::string uncertainty_method;
    std::string optimiser;
    std::vector<std::string> warnings;
    bool ok = true;                   // false: nothing could be identified (exit 3)
    std::string failure;              // why
};

// Throws IdentifyInputError (unknown or non-bench key) or IdentifyFitError (nothing the
// recordings can identify, a simulation that fails at the prior, NLopt failing).
IdentifyResult identify(const std::vector<IdentifyData>& recs, const IdentifyData* holdout,
                        const IdentifyOptions& opt);

// ---- Output (identify_report.cpp)
// {"params": {...}, "fit": {...}, "holdout": {...}|null, ...} as docs/identify.md says.
std::string identify_json(const IdentifyResult& r, const std::vector<IdentifyData>& recs);
// The comment header of the plant file: how it was found.
std::string identify_plant_comment(const IdentifyResult& r, const std::vector<IdentifyData>& recs);
// A human-readable table.
std::string identify_text(const IdentifyResult& r, const std::vector<IdentifyData>& recs);

}  // namespace suspd::tuning
