// `suspd identify`: the output-error fit (NLopt, bounded, derivative-free, on normalised
// parameters), its Gauss-Newton uncertainty and the identifiability checks.
#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>

#include "suspd/config/plant_table.hpp"
#include "suspd/tuning/identify.hpp"

namespace suspd::tuning {
namespace {

constexpr double kBad = 1e6;  // the cost of parameters the plant refuses or that diverge

// One fitted parameter on [0, 1]: log-scaled between lo and hi when lo > 0, else linear.
struct Axis {
    const config::PlantField* f = nullptr;
    double lo = 0.0, hi = 1.0;
    bool log = false;
    double value(double th) const {
        th = std::clamp(th, 0.0, 1.0);
        return log ? lo * std::exp(th * std::log(hi / lo)) : lo + th * (hi - lo);
    }
    double theta(double v) const {
        const double th = log ? (v > 0 ? std::log(v / lo) / std::log(hi / lo) : 0.0) : (v - lo) / (hi - lo);
        return std::clamp(th, 0.0, 1.0);
    }
    double dvalue(double th) const {  // d value / d theta
        return log ? value(th) * std::log(hi / lo) : hi - lo;
    }
};

// The keys that only act through the valve: a constant voltage cannot show them (kin also
// enters the air spring's stiffness through P = kin u, but at a constant u that is a
// constant stiffness, indistinguishable from ks).
bool valve_key(const std::string& k) { return k == "tau_v" || k == "slew" || k == "kin" || k == "Aas"; }

// Default search range for a parameter whose prior is 0 ("none").
bool zero_prior_range(const std::string& k, double& lo, double& hi, bool& logscale) {
    if (k == "tau_v") { lo = 0.0; hi = 0.2; logscale = false; return true; }
    if (k == "cs") { lo = 0.0; hi = 3000.0; logscale = false; return true; }
    if (k == "slew") { lo = 10.0; hi = 1.0e4; logscale = true; return true; }  // 0 = no limit: start at the top
    return false;
}

Axis make_axis(const config::PlantField& f, double prior, double factor, const std::vector<IdentifyOptions::Range>& ranges) {
    Axis a;
    a.f = &f;
    const std::string key = f.key;
    bool given = false;
    for (const auto& r : ranges)
        if (r.key == key) {
            a.lo = r.lo;
            a.hi = r.hi;
            a.log = r.lo > 0.0;
            given = true;
        }
    if (!given) {
        if ((key == "tau_v" || key == "cs") && prior > 0.0) {
            // 0 (no lag, no damper) is a value these can have: search linearly from it.
            double lo0 = 0.0, hi0 = 0.0;
            bool lg = false;
            zero_prior_range(key, lo0, hi0, lg);
            a.lo = 0.0;
            a.hi = std::max(prior * factor, hi0);
            a.log = false;
        } else if (prior > 0.0) {
            a.lo = prior / factor;
            a.hi = prior * factor;
            a.log = true;
        } else if (!zero_prior_range(key, a.lo, a.hi, a.log)) {
            throw IdentifyInputError("plant." + key + " has the prior 0: give a nonzero one (--plant) or --range " + key +
                                     "=LO:HI");
        }
    }
    // Inside the loader's bounds (an open end nudged in).
    const double span = a.hi - a.lo;
    double lo = std::max(a.lo, f.lo), hi = std::min(a.hi, f.hi);
    if (f.lo_open && lo <= f.lo) lo = f.lo + 1e-9 * std::max(1.0, std::fabs(span));
    if (f.hi_open && hi >= f.hi) hi = f.hi - 1e-9 * std::max(1.0, std::fabs(span));
    if (!(hi > lo)) throw IdentifyInputError("plant." + key + ": empty search range inside the loader's bounds");
    a.lo = lo;
    a.hi = hi;
    if (a.log && !(a.lo > 0.0)) a.log = false;
    return a;
}

// Signals compared, in order.
enum Sig { kX1 = 0, kX3 = 1, kAcc = 2, kSigs = 3 };

struct RecWeights {
    double w[kSigs] = {0, 0, 0};  // 1 / (var(measured) N_used n_recs): cost = sum of NRMSE^2, averaged over recordings
    std::size_t used = 0;
};

const std::vector<double>& meas(const IdentifyData& d, int s) { return s == kX1 ? d.x1 : s == kX3 ? d.x3 : d.acc; }
const std::vector<double>& simd(const SimulatedSignals& o, int s) { return s == kX1 ? o.x1 : s == kX3 ? o.x3 : o.acc; }

class Problem {
public:
    Problem(const std::vector<IdentifyData>& recs, const IdentifyOptions& opt, unsigned threads)
        : recs_(recs), opt_(opt), threads_(threads), work_(recs.size()) {
        for (const IdentifyData& d : recs) {
            RecWeights rw;
            for (int s = 0; s < kSigs; ++s) {
                const auto& m = meas(d, s);
                double n = 0, sm = 0, smm = 0;
                for (std::size_t k = 0; k < m.size(); ++k)
                    if (d.use[k] != 0) {
                        n += 1;
                        sm += m[k];
                        smm += m[k] * m[k];
                    }
                const double var = n > 1 ? smm / n - (sm / n) * (sm / n) : 0.0;
                rw.used = static_cast<std::size_t>(n);
                // A signal that does not move carries no information (and no scale).
                rw.w[s] = var > 1e-18 && n > 0 ? 1.0 / (var * n * static_cast<double>(recs.size())) : 0.0;
            }
            weights_.push_back(rw);
        }
    }

    void set_axes(std::vector<Axis> axes) { axes_ = std::move(axes); }
    const std::vector<Axis>& axes() const { return axes_; }
    const RecWeights& weights(std::size_t i) const { return weights_[i]; }

    sim::PlantParams params_at(const double* th) const {
        sim::PlantParams p = opt_.prior;
        for (std::size_t i = 0; i < axes_.size(); ++i) axes_[i].f->set(p, axes_[i].value(th[i]));
        return p;
    }

    // Simulates every recording at p into ws (one workspace per recording); false on failure.
    bool simulate(const sim::PlantParams& p, std::vector<SimulatedSignals>& ws, std::string* why) const {
        ws.resize(recs_.size());
        if (recs_.size() == 1 || threads_ <= 1) {
            for (std::size_t i = 0; i < recs_.size(); ++i)
                if (!simulate_open_loop(recs_[i], p, ws[i], why)) return false;
            return true;
        }
        std::vector<char> ok(recs_.size(), 1);
        std::vector<std::string> whys(recs_.size());
        run_parallel(recs_.size(), [&](std::size_t i) { ok[i] = simulate_open_loop(recs_[i], p, ws[i], &whys[i]); });
        for (std::size_t i = 0; i < recs_.size(); ++i)
            if (!ok[i]) {
                if (why != nullptr) *why = recs_[i].file + ": " + whys[i];
                return false;
            }
        return true;
    }

    double cost_of(const std::vector<SimulatedSignals>& ws) const {
        double c = 0.0;
        for (std::size_t i = 0; i < recs_.size(); ++i) {
            const IdentifyData& d = recs_[i];
            for (int s = 0; s < kSigs; ++s) {
                const double w = weights_[i].w[s];
                if (w == 0.0) continue;
                const auto& m = meas(d, s);
                const auto& y = simd(ws[i], s);
                double acc = 0.0;
                for (std::size_t k = 0; k < m.size(); ++k)
                    if (d.use[k] != 0) {
                        const double e = m[k] - y[k];
                        acc += e * e;
                    }
                c += w * acc;
            }
        }
        return c;
    }

    double cost(const double* th) {
        ++evals_;
        std::string why;
        if (!simulate(params_at(th), work_, &why)) {
            last_failure_ = why;
            return kBad;
        }
        const double c = cost_of(work_);
        if (!std::isfinite(c)) return kBad;
        if (c < best_cost_) {
            best_cost_ = c;
            best_.assign(th, th + axes_.size());
        }
        return c;
    }

    template <class F>
    void run_parallel(std::size_t n, F&& f) const {
        const unsigned t = std::max(1u, std::min<unsigned>(threads_, static_cast<unsigned>(n)));
        if (t <= 1) {
            for (std::size_t i = 0; i < n; ++i) f(i);
            return;
        }
        std::vector<std::thread> pool;
        for (unsigned w = 0; w < t; ++w)
            pool.emplace_back([&, w] {
                for (std::size_t i = w; i < n; i += t) f(i);
            });
        for (auto& th : pool) th.join();
    }

    void reset_best() {
        best_cost_ = std::numeric_limits<double>::infinity();
        best_.clear();
    }
    int evals_ = 0;
    double best_cost_ = std::numeric_limits<double>::infinity();
    std::vector<double> best_;
    std::string last_failure_;

    const std::vector<IdentifyData>& recs() const { return recs_; }
    unsigned threads() const { return threads_; }

private:
    const std::vector<IdentifyData>& recs_;
    const IdentifyOptions& opt_;
    unsigned threads_;
    std::vector<RecWeights> weights_;
    std::vector<Axis> axes_;
    std::vector<SimulatedSignals> work_;
};

double nlopt_cost(unsigned n, const double* x, double* grad, void* data) {
    (void)n;
    (void)grad;  // derivative-free algorithms only
    return static_cast<Problem*>(data)->cost(x);
}

// Minimises over the problem's axes from th0; returns the best point seen.
std::vector<double> minimise(Problem& pb, std::vector<double> th0, const IdentifyOptions& opt, std::string& algo) {
    const unsigned n = static_cast<unsigned>(th0.size());
    pb.reset_best();
    if (opt.global_evals > 0) {
        nlopt::srand(opt.seed);
        nlopt::opt g(nlopt::GN_CRS2_LM, n);
        g.set_lower_bounds(std::vector<double>(n, 0.0));
        g.set_upper_bounds(std::vector<double>(n, 1.0));
        g.set_min_objective(nlopt_cost, &pb);
        g.set_maxeval(opt.global_evals);
        double f = 0.0;
        try {
            g.optimize(th0, f);
        } catch (const std::exception&) {
            // roundoff or a forced stop: keep the best seen
        }
        if (!pb.best_.empty()) th0 = pb.best_;
        algo = "GN_CRS2_LM (" + std::to_string(opt.global_evals) + " evaluations), then LN_BOBYQA";
    } else {
        algo = "LN_BOBYQA";
    }
    nlopt::srand(opt.seed);
    nlopt::opt o(nlopt::LN_BOBYQA, n);
    o.set_lower_bounds(std::vector<double>(n, 0.0));
    o.set_upper_bounds(std::vector<double>(n, 1.0));
    o.set_min_objective(nlopt_cost, &pb);
    o.set_xtol_rel(opt.xtol_rel);
    o.set_xtol_abs(std::vector<double>(n, 1e-7));
    o.set_ftol_rel(1e-12);
    o.set_maxeval(std::max(10, opt.max_evals));
    o.set_initial_step(std::vector<double>(n, 0.05));
    double f = 0.0;
    try {
        o.optimize(th0, f);
    } catch (const nlopt::roundoff_limited&) {
    } catch (const nlopt::forced_stop&) {
    } catch (const std::invalid_argument& e) {
        throw IdentifyFitError(std::string("NLopt refused the problem: ") + e.what());
    } catch (const std::runtime_error& e) {
        if (pb.best_.empty()) throw IdentifyFitError(std::string("NLopt failed: ") + e.what());
    }
    return pb.best_.empty() ? th0 : pb.best_;
}

// Solves the symmetric positive definite A (p x p) for its inverse by Cholesky; false when
// not positive definite (to working precision).
bool spd_inverse(std::vector<double> A, std::size_t p, std::vector<double>& inv) {
    std::vector<double> L(p * p, 0.0);
    for (std::size_t j = 0; j < p; ++j) {
        double s = A[j * p + j];
        for (std::size_t k = 0; k < j; ++k) s -= L[j * p + k] * L[j * p + k];
        if (!(s > 1e-13 * std::fabs(A[j * p + j])) || !(s > 0)) return false;
        L[j * p + j] = std::sqrt(s);
        for (std::size_t i = j + 1; i < p; ++i) {
            double t = A[i * p + j];
            for (std::size_t k = 0; k < j; ++k) t -= L[i * p + k] * L[j * p + k];
            L[i * p + j] = t / L[j * p + j];
        }
    }
    inv.assign(p * p, 0.0);
    for (std::size_t c = 0; c < p; ++c) {
        std::vector<double> y(p, 0.0);
        for (std::size_t i = 0; i < p; ++i) {
            double t = i == c ? 1.0 : 0.0;
            for (std::size_t k = 0; k < i; ++k) t -= L[i * p + k] * y[k];
            y[i] = t / L[i * p + i];
        }
        for (std::size_t ii = p; ii-- > 0;) {
            double t = y[ii];
            for (std::size_t k = ii + 1; k < p; ++k) t -= L[k * p + ii] * inv[k * p + c];
            inv[ii * p + c] = t / L[ii * p + ii];
        }
    }
    return true;
}

struct Uncertainty {
    std::vector<double> sigma_theta;  // per axis, NaN where the curvature is ~0
    std::vector<std::string> singular_reason;
    bool ok = true;
    double n_eff = std::numeric_limits<double>::infinity();  // smallest effective sample count of a signal, n/c
};

// Gauss-Newton (sandwich) covariance of the weighted output-error estimate at th:
//   A = sum_s w_s J_s'J_s,  B = sum_s w_s^2 c_s s2_s J_s'J_s,  Cov = A^-1 B A^-1,
// J_s the central-difference Jacobian of signal s's simulated output in the normalised
// parameters, s2_s its residual variance and c_s = (1 + rho)/(1 - rho) the AR(1) long-run
// variance factor of its residuals (residuals are not white: model error and filtered noise
// make neighbouring samples alike, and treating them as independent would understate the
// spread).
Uncertainty gauss_newton(Problem& pb, const std::vector<double>& th) {
    const std::size_t p = th.size();
    const auto& recs = pb.recs();
    Uncertainty u;
    u.sigma_theta.assign(p, std::numeric_limits<double>::quiet_NaN());
    u.singular_reason.assign(p, "");

    std::vector<SimulatedSignals> base;
    std::string why;
    if (!pb.simulate(pb.params_at(th.data()), base, &why)) {
        u.ok = false;
        return u;
    }
    // Plus and minus simulations per axis (in parallel: they are independent).
    std::vector<std::vector<SimulatedSignals>> plus(p), minus(p);
    std::vector<double> step(p, 0.0);
    std::vector<char> sim_ok(2 * p, 1);
    const double h = 1e-3;
    pb.run_parallel(2 * p, [&](std::size_t job) {
        const std::size_t i = job / 2;
        const bool up = job % 2 == 0;
        std::vector<double> t2 = th;
        // Central where possible, one-sided at a bound.
        double hp = std::min(h, 1.0 - th[i]), hm = std::min(h, th[i]);
        if (hp < 0.5 * h) hp = 0.0;
        if (hm < 0.5 * h) hm = 0.0;
        if (hp == 0.0 && hm == 0.0) hp = h;
        t2[i] = up ? th[i] + hp : th[i] - hm;
        if (up) step[i] = hp + hm;
        if ((up && hp == 0.0) || (!up && hm == 0.0)) return;  // uses base instead
        Problem* q = &pb;
        std::vector<SimulatedSignals>& dst = up ? plus[i] : minus[i];
        sim_ok[job] = q->simulate(q->params_at(t2.data()), dst, nullptr) ? 1 : 0;
    });
    for (std::size_t i = 0; i < p; ++i) {
        if (plus[i].empty()) plus[i] = base;
        if (minus[i].empty()) minus[i] = base;
    }
    for (char c : sim_ok)
        if (c == 0) {
            u.ok = false;
            return u;
        }

    std::vector<double> A(p * p, 0.0), B(p * p, 0.0);
    std::vector<double> col(p);
    for (std::size_t r = 0; r < recs.size(); ++r) {
        const IdentifyData& d = recs[r];
        for (int s = 0; s < kSigs; ++s) {
            const double w = pb.weights(r).w[s];
            if (w == 0.0) continue;
            const auto& m = meas(d, s);
            const auto& y0 = simd(base[r], s);
            // Residual variance and lag-1 autocorrelation.
            double n = 0, see = 0, lag = 0, prev = 0;
            bool have_prev = false;
            for (std::size_t k = 0; k < m.size(); ++k) {
                if (d.use[k] == 0) {
                    have_prev = false;
                    continue;
                }
                const double e = m[k] - y0[k];
                n += 1;
                see += e * e;
                if (have_prev) lag += e * prev;
                prev = e;
                have_prev = true;
            }
            if (n < 2) continue;
            const double s2 = see / n;
            const double rho = s2 > 0 ? std::clamp(lag / see, 0.0, 0.999) : 0.0;
            const double c = (1.0 + rho) / (1.0 - rho);
            u.n_eff = std::min(u.n_eff, n / c);
            std::vector<double> JtJ(p * p, 0.0);
            for (std::size_t k = 0; k < m.size(); ++k) {
                if (d.use[k] == 0) continue;
                for (std::size_t i = 0; i < p; ++i)
                    col[i] = (simd(plus[i][r], s)[k] - simd(minus[i][r], s)[k]) / step[i];
                for (std::size_t i = 0; i < p; ++i)
                    for (std::size_t j = 0; j <= i; ++j) JtJ[i * p + j] += col[i] * col[j];
            }
            for (std::size_t i = 0; i < p; ++i)
                for (std::size_t j = 0; j <= i; ++j) {
                    A[i * p + j] += w * JtJ[i * p + j];
                    B[i * p + j] += w * w * c * s2 * JtJ[i * p + j];
                }
        }
    }
    for (std::size_t i = 0; i < p; ++i)
        for (std::size_t j = 0; j < i; ++j) {
            A[j * p + i] = A[i * p + j];
            B[j * p + i] = B[i * p + j];
        }
    // Curvature ~0: the objective does not see the parameter at all.
    double amax = 0.0;
    for (std::size_t i = 0; i < p; ++i) amax = std::max(amax, A[i * p + i]);
    bool any_flat = false;
    for (std::size_t i = 0; i < p; ++i)
        if (!(A[i * p + i] > 1e-12 * amax) || !(A[i * p + i] > 0)) {
            u.singular_reason[i] = "the objective's curvature in it is ~0: the recordings do not respond to it";
            any_flat = true;
        }
    if (any_flat) return u;
    std::vector<double> Ai;
    if (!spd_inverse(A, p, Ai)) {
        // Not separable: flag the one with the largest inverse diagonal by a pseudo-inverse
        // of the scaled matrix would be better; the weakest diagonal is a fair stand-in.
        std::size_t worst = 0;
        for (std::size_t i = 1; i < p; ++i)
            if (A[i * p + i] < A[worst * p + worst]) worst = i;
        u.singular_reason[worst] = "not separable from the other parameters (the curvature matrix is singular)";
        return u;
    }
    // Cov = Ai B Ai
    std::vector<double> T(p * p, 0.0);
    for (std::size_t i = 0; i < p; ++i)
        for (std::size_t j = 0; j < p; ++j) {
            double t = 0.0;
            for (std::size_t k = 0; k < p; ++k) t += Ai[i * p + k] * B[k * p + j];
            T[i * p + j] = t;
        }
    for (std::size_t i = 0; i < p; ++i) {
        double v = 0.0;
        for (std::size_t k = 0; k < p; ++k) v += T[i * p + k] * Ai[k * p + i];
        u.sigma_theta[i] = std::sqrt(std::max(v, 0.0));
    }
    return u;
}

double stddev(const std::vector<double>& x, const std::vector<std::uint8_t>* use = nullptr) {
    double n = 0, s = 0, ss = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        if (use != nullptr && (*use)[k] == 0) continue;
        n += 1;
        s += x[k];
        ss += x[k] * x[k];
    }
    if (n < 2) return 0.0;
    return std::sqrt(std::max(0.0, ss / n - (s / n) * (s / n)));
}

std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return b;
}

}  // namespace

IdentifyResult identify(const std::vector<IdentifyData>& recs, const IdentifyData* holdout, const IdentifyOptions& opt) {
    const auto wall0 = std::chrono::steady_clock::now();
    if (recs.empty()) throw IdentifyInputError("no recording to fit");
    IdentifyResult res;
    res.uncertainty_method =
        "gauss-newton: sandwich covariance from a central finite-difference Jacobian of the residuals, "
        "residual variance per signal inflated by its AR(1) factor (1+rho)/(1-rho)";

    // The parameters: known, bench properties, each once.
    std::vector<const config::PlantField*> fields;
    for (const std::string& k : opt.params) {
        const config::PlantField* f = config::find_plant_field(k);
        if (f == nullptr) {
            std::string keys;
            for (const auto& g : config::plant_fields())
                if (g.bench) keys += std::string(keys.empty() ? "" : ", ") + g.key;
            throw IdentifyInputError("unknown plant parameter '" + k + "'; allowed: " + keys);
        }
        if (!f->bench)
            throw IdentifyInputError("plant." + k + " describes the run, not the bench: it is not identified (" + f->help + ")");
        if (std::find(fields.begin(), fields.end(), f) != fields.end())
            throw IdentifyInputError("parameter '" + k + "' given twice");
        fields.push_back(f);
    }
    if (fields.empty()) throw IdentifyInputError("--params names no parameter");
    for (const auto& r : opt.ranges) {
        if (config::find_plant_field(r.key) == nullptr) throw IdentifyInputError("--range: unknown plant parameter '" + r.key + "'");
        if (!(r.hi > r.lo)) throw IdentifyInputError("--range " + r.key + ": HI must exceed LO");
    }

    // Estimates start as the prior, unidentifiable until shown otherwise.
    std::vector<Axis> axes;
    for (const config::PlantField* f : fields) {
        ParamEstimate e;
        e.key = f->key;
        e.unit = f->unit;
        e.prior = f->get(opt.prior);
        e.value = e.prior;
        const Axis a = make_axis(*f, e.prior, opt.range_factor, opt.ranges);
        e.search_lo = a.lo;
        e.search_hi = a.hi;
        axes.push_back(a);
        res.params.push_back(e);
    }
    res.plant = opt.prior;
    res.optimiser = "none";

    // Excitation: what the recordings can show at all.
    double u_std = 0.0, zr_std = 0.0;
    std::size_t used = 0;
    bool disturbed = false;  // a known scripted disturbance (d1, the mass change) moves the plant too
    for (const IdentifyData& d : recs) {
        disturbed = disturbed || d.conditions.d1_amp > 0.0 || d.conditions.mass_amp > 0.0;
        u_std = std::max(u_std, stddev(d.u, &d.use));
        zr_std = std::max(zr_std, stddev(d.zr, &d.use));
        for (auto u : d.use) used += u;
    }
    const bool valve_still = u_std < 1e-3;    // V: a few DAC steps
    const bool road_still = zr_std < 1e-6;    // m: below the road signal's resolution at bench level
    std::vector<char> free(fields.size(), 1);
    auto fix = [&](std::size_t i, const std::string& why) {
        free[i] = 0;
        res.params[i].identifiable = false;
        res.params[i].value = res.params[i].prior;
        res.params[i].uncertainty = std::numeric_limits<double>::quiet_NaN();
        res.params[i].reason = why;
    };
    const std::size_t min_ticks = std::max<std::size_t>(100, 20 * fields.size());
    if (used < min_ticks) {
        for (std::size_t i = 0; i < fields.size(); ++i)
            fix(i, "too short: " + std::to_string(used) + " ticks count after the settling window (need " +
                       std::to_string(min_ticks) + ")");
    } else if (valve_still && road_still && !disturbed) {
        for (std::size_t i = 0; i < fields.size(); ++i)
            fix(i, "nothing is excited: the road is still (std " + fmt(zr_std) + " m) and the valve constant (std " +
                       fmt(u_std) + " V)");
    } else if (valve_still) {
        for (std::size_t i = 0; i < fields.size(); ++i)
            if (valve_key(fields[i]->key))
                fix(i, "the valve voltage is constant (std " + fmt(u_std) +
                           " V, e.g. the passive controller): the regulator's gain, lag and slew are not excited");
    }
    if (!valve_still) {
        for (std::size_t i = 0; i < fields.size(); ++i)
            if (std::string(fields[i]->key) == "slew") {
                // The fastest the written voltage moves between ticks: a slew limit above it never acts.
                double vmax = 0.0;
                for (const IdentifyData& d : recs)
                    for (std::size_t k = 1; k < d.u.size(); ++k)
                        vmax = std::max(vmax, std::fabs(d.u[k] - d.u[k - 1]) / (d.t[k] - d.t[k - 1]));
                res.warnings.push_back("the written voltage moves at most " + fmt(vmax) +
                                       " V/s between ticks: a slew limit well above that cannot show");
            }
    }

    Problem pb(recs, opt, opt.threads != 0 ? opt.threads : std::max(1u, std::thread::hardware_concurrency()));
    for (std::size_t i = 0; i < recs.size(); ++i)
        for (int s = 0; s < kSigs; ++s)
            if (pb.weights(i).w[s] == 0.0)
                res.warnings.push_back(recs[i].file + ": the measured " + (s == kX1 ? "x1" : s == kX3 ? "x3" : "acc") +
                                       " does not move: left out of the objective");

    // The prior's fit.
    {
        std::vector<SimulatedSignals> ws;
        std::string why;
        if (!pb.simulate(opt.prior, ws, &why)) throw IdentifyFitError("the prior plant does not simulate: " + why);
        res.prior_cost = pb.cost_of(ws);
        res.cost = res.prior_cost;
    }

    // Fit, check, fix what the data cannot show at its prior, refit: at most a few rounds.
    for (int round = 0; round < 4; ++round) {
        std::vector<std::size_t> idx;
        for (std::size_t i = 0; i < fields.size(); ++i)
            if (free[i] != 0) idx.push_back(i);
        if (idx.empty()) break;
        std::vector<Axis> sub;
        std::vector<double> th0;
        for (std::size_t i : idx) {
            sub.push_back(axes[i]);
            th0.push_back(axes[i].theta(res.params[i].value));  // the last round's estimate
        }
        // The fixed ones sit at their priors (opt.prior holds them).
        pb.set_axes(sub);
        std::string algo;
        const std::vector<double> th = minimise(pb, th0, opt, algo);
        res.optimiser = algo;
        res.cost = pb.best_cost_;
        if (!std::isfinite(res.cost) || res.cost >= kBad)
            throw IdentifyFitError("the fit failed: no parameter set simulates" +
                                   (pb.last_failure_.empty() ? std::string() : " (" + pb.last_failure_ + ")"));
        const Uncertainty un = gauss_newton(pb, th);
        if (!un.ok) throw IdentifyFitError("the fitted plant does not simulate around its optimum");
        bool refit = false;
        bool singular = false;
        for (const std::string& why : un.singular_reason) singular = singular || !why.empty();
        if (singular) {
            // Fix those the objective cannot see, keep the others' estimates as the next start,
            // and judge them on the refit (their covariance here is not defined).
            for (std::size_t j = 0; j < idx.size(); ++j) {
                if (!un.singular_reason[j].empty()) fix(idx[j], un.singular_reason[j]);
                else res.params[idx[j]].value = sub[j].value(th[j]);
            }
            continue;
        }
        for (std::size_t j = 0; j < idx.size(); ++j) {
            const std::size_t i = idx[j];
            ParamEstimate& e = res.params[i];
            e.value = sub[j].value(th[j]);
            e.uncertainty = un.sigma_theta[j] * sub[j].dvalue(th[j]);
            e.identifiable = true;
            e.reason.clear();
            // On a search bound that is not the loader's own (0 for a damper is a value, not a limit).
            e.at_bound = (th[j] < 1e-4 && sub[j].lo > sub[j].f->lo) || (th[j] > 1.0 - 1e-4 && sub[j].hi < sub[j].f->hi);
            const double scale = std::max(std::fabs(e.value), 0.01 * std::max(std::fabs(e.search_hi), std::fabs(e.search_lo)));
            if (!un.singular_reason[j].empty()) {
                fix(i, un.singular_reason[j]);
                refit = true;
            } else if (!(e.uncertainty <= opt.max_rel_uncertainty * scale)) {
                fix(i, "its uncertainty (" + fmt(e.uncertainty) + " " + e.unit + ") is comparable to its value (" +
                           fmt(e.value) + "): the recordings do not determine it");
                refit = true;
            }
        }
        if (!refit) break;
    }
    // A slew limit is either there or not ("none", the prior 0, is outside any search range,
    // and the objective is flat wherever the limit never binds): keep it only when it
    // improves the fit significantly over none, by a likelihood-ratio test on the cost
    // (chi-square, 1 degree of freedom, 99 %: dJ/J > 6.63/n_eff).
    for (std::size_t i = 0; i < fields.size(); ++i) {
        if (std::string(fields[i]->key) != "slew" || !res.params[i].identifiable || res.params[i].prior != 0.0) continue;
        std::vector<std::size_t> idx;
        for (std::size_t j = 0; j < fields.size(); ++j)
            if (j != i && res.params[j].identifiable) idx.push_back(j);
        std::vector<Axis> sub;
        std::vector<double> th0;
        for (std::size_t j : idx) {
            sub.push_back(axes[j]);
            th0.push_back(axes[j].theta(res.params[j].value));
        }
        const double j_with = res.cost;
        double j_none = 0.0;
        std::vector<double> th;
        Uncertainty un;
        if (idx.empty()) {
            std::vector<SimulatedSignals> ws;
            j_none = pb.simulate(opt.prior, ws, nullptr) ? pb.cost_of(ws) : kBad;
        } else {
            pb.set_axes(sub);
            std::string algo;
            th = minimise(pb, th0, opt, algo);
            j_none = pb.best_cost_;
            un = gauss_newton(pb, th);
        }
        // n_eff from the residuals of the fit without the limit (nearly the same as with it).
        const double rel = j_with > 0 ? (j_none - j_with) / j_with : 0.0;
        const double n_eff = std::isfinite(un.n_eff) ? un.n_eff : static_cast<double>(used);
        if (rel < 6.63 / n_eff && un.ok) {
            fix(i, "a slew limit does not improve the fit significantly over none (cost " + fmt(j_none) + " without, " +
                       fmt(j_with) + " with it; needs a relative gain above " + fmt(6.63 / n_eff) + ")");
            for (std::size_t jj = 0; jj < idx.size(); ++jj) {
                ParamEstimate& e = res.params[idx[jj]];
                e.value = sub[jj].value(th[jj]);
                e.uncertainty = un.sigma_theta[jj] * sub[jj].dvalue(th[jj]);
            }
            res.cost = j_none;
        }
    }
    res.evaluations = pb.evals_;

    for (std::size_t i = 0; i < fields.size(); ++i) {
        ParamEstimate& e = res.params[i];
        fields[i]->set(res.plant, e.value);
        if (e.identifiable && e.at_bound)
            res.warnings.push_back("plant." + e.key + " ended at its search bound [" + fmt(e.search_lo) + ", " +
                                   fmt(e.search_hi) + "]: widen it (--range " + e.key + "=LO:HI or --range-factor)");
    }
    bool any = false;
    for (const auto& e : res.params) any = any || e.identifiable;
    if (!any) {
        res.ok = false;
        res.failure = "no parameter can be identified from these recordings";
        res.cost = res.prior_cost;
    }

    std::vector<const IdentifyData*> ptrs;
    for (const IdentifyData& d : recs) ptrs.push_back(&d);
    res.fit = fit_figures(ptrs, res.plant);
    res.prior_fit = fit_figures(ptrs, opt.prior);
    for (const IdentifyData& d : recs) res.per_recording.push_back({d.file, fit_figures({&d}, res.plant)});
    if (holdout != nullptr) {
        res.holdout = fit_figures({holdout}, res.plant);
        res.holdout_file = holdout->file;
    }
    res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return res;
}

}  // namespace suspd::tuning
