// `suspd identify`: the simulated bench driven open-loop by a recording's own inputs, seen
// through the same sensor model, and the fit figures of a parameter set.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "suspd/config/plant_table.hpp"
#include "suspd/sim/plant.hpp"
#include "suspd/tuning/identify.hpp"

namespace suspd::tuning {
namespace {

// The road plate's measured position, linearly interpolated between ticks. The plant asks
// for times that only move forward (t, t + h/2, t + h), so a cursor makes each call O(1)
// where a binary search would be O(log n); one virtual call per RK4 node (~2 ns against a
// ~140 ns step) is what the Plant's interface costs.
class TickRoad final : public sim::Road {
public:
    TickRoad(const std::vector<double>& t, const std::vector<double>& z) : t_(t.data()), z_(z.data()), n_(t.size()) {}
    double zr(double t) const noexcept override {
        if (!(t > t_[0])) return z_[0];
        if (t >= t_[n_ - 1]) return z_[n_ - 1];
        while (t_[i_ + 1] <= t) ++i_;
        while (t_[i_] > t) --i_;
        const double w = (t - t_[i_]) / (t_[i_ + 1] - t_[i_]);
        return z_[i_] + w * (z_[i_ + 1] - z_[i_]);
    }

private:
    const double* t_;
    const double* z_;
    std::size_t n_;
    mutable std::size_t i_ = 0;
};

}  // namespace

sim::PlantParams plant_for(const IdentifyData& d, const sim::PlantParams& bench) {
    sim::PlantParams p = bench;
    for (const config::PlantField& f : config::plant_fields())
        if (!f.bench) f.set(p, f.get(d.conditions));
    p.mass_weight = d.conditions.mass_weight;
    return p;
}

bool simulate_open_loop(const IdentifyData& d, const sim::PlantParams& bench, SimulatedSignals& out, std::string* why) {
    const std::size_t n = d.t.size();
    out.x1.resize(n);
    out.x3.resize(n);
    out.acc.resize(n);
    if (n == 0) return true;
    const sim::PlantParams p = plant_for(d, bench);
    std::unique_ptr<sim::Plant> plant;
    try {
        plant = std::make_unique<sim::Plant>(p);
    } catch (const std::invalid_argument& e) {
        if (why != nullptr) *why = e.what();
        return false;
    }
    if (d.init_rest) {
        sim::PlantState s{};
        s.uv = p.u0;  // as Plant::reset(): at rest, the regulator at its bias
        plant->reset(s);
    } else {
        plant->reset(d.init);
    }
    const TickRoad road(d.t, d.zr);

    // The nominal period, as the simulated DAQ integrates it: N substeps of 1/(rate N).
    const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / d.rate_hz));
    const int m_nom = std::max(1, static_cast<int>(std::lround(d.plant_rate_hz / d.rate_hz)));
    const double h_nom = 1.0 / (d.rate_hz * m_nom);
    const double h_target = 1.0 / d.plant_rate_hz;

    // The accelerometer (sim/sensors.hpp): bias, matched-z first-order high-pass at the
    // sample rate (for a longer interval the pole of that interval), clipping.
    const bool hp = d.accel.corner_hz > 0.0;
    const double wc = 2.0 * std::numbers::pi * d.accel.corner_hz;
    const double a_nom = hp ? std::exp(-wc / d.rate_hz) : 0.0;
    double x_prev = 0.0, y_prev = 0.0;

    for (std::size_t k = 0; k < n; ++k) {
        double a_hp = a_nom;
        if (k > 0) {
            const std::int64_t dt_ns = d.t_ns[k] - d.t_ns[k - 1];
            int m = m_nom;
            double h = h_nom;
            if (dt_ns != period_ns) {  // missed slots (or a jittery clock): the real interval
                const double dt = static_cast<double>(dt_ns) * 1e-9;
                m = std::max(1, static_cast<int>(std::lround(dt / h_target)));
                h = dt / m;
                if (hp) a_hp = std::exp(-wc * dt);
            }
            const double u = d.u[k - 1];  // written at tick k-1, held until this read
            for (int j = 0; j < m; ++j) {
                if (!plant->step(u, h, road)) {
                    if (why != nullptr) {
                        const char* s = plant->nonfinite_state();
                        *why = std::string("the plant went non-finite (") + (s != nullptr ? s : "?") + ") at t = " +
                               std::to_string(plant->time()) + " s";
                    }
                    return false;
                }
            }
        }
        const sim::PlantState& s = plant->state();
        out.x1[k] = s.x1;
        out.x3[k] = s.x3;
        const double x = plant->outputs().acc + d.accel.bias;
        double y = x;
        if (hp) {
            if (k == 0 && !d.init_rest) {
                y = d.acc0;  // the coupling's state at the start is what the sensor read
            } else {
                y = a_hp * y_prev + (x - x_prev);
            }
            y_prev = y;
        }
        x_prev = x;
        out.acc[k] = std::clamp(y, -d.accel.range, d.accel.range);
    }

    // The daemon zeroes its readings by their means over the zeroing window.
    if (d.zero_window > 0 && d.zero_window < n) {
        double m1 = 0.0, m3 = 0.0, ma = 0.0;
        for (std::size_t k = 0; k < d.zero_window; ++k) {
            m1 += out.x1[k];
            m3 += out.x3[k];
            ma += out.acc[k];
        }
        const double inv = 1.0 / static_cast<double>(d.zero_window);
        m1 *= inv;
        m3 *= inv;
        ma *= inv;
        for (std::size_t k = d.zero_window; k < n; ++k) {
            out.x1[k] -= m1;
            out.x3[k] -= m3;
            out.acc[k] -= ma;
        }
    }
    return true;
}

namespace {

struct Moments {
    double n = 0, sm = 0, smm = 0, se = 0, see = 0;
    void add(double meas, double e) {
        n += 1;
        sm += meas;
        smm += meas * meas;
        se += e;
        see += e * e;
    }
    SignalFit fit() const {
        SignalFit f;
        f.n = static_cast<std::size_t>(n);
        if (n < 2) return f;
        const double var_m = smm / n - (sm / n) * (sm / n);
        const double var_e = see / n - (se / n) * (se / n);
        const double std_m = std::sqrt(std::max(var_m, 0.0));
        f.nrmse = std_m > 0 ? std::sqrt(see / n) / std_m : std::numeric_limits<double>::infinity();
        f.vaf = var_m > 0 ? 100.0 * (1.0 - var_e / var_m) : -std::numeric_limits<double>::infinity();
        return f;
    }
};

}  // namespace

FitFigures fit_figures(const std::vector<const IdentifyData*>& recs, const sim::PlantParams& bench) {
    Moments m1, m3, ma;
    SimulatedSignals s;
    for (const IdentifyData* d : recs) {
        std::string why;
        if (!simulate_open_loop(*d, bench, s, &why)) throw IdentifyFitError(d->file + ": " + why);
        for (std::size_t k = 0; k < d->t.size(); ++k) {
            if (d->use[k] == 0) continue;
            m1.add(d->x1[k], d->x1[k] - s.x1[k]);
            m3.add(d->x3[k], d->x3[k] - s.x3[k]);
            ma.add(d->acc[k], d->acc[k] - s.acc[k]);
        }
    }
    return FitFigures{m1.fit(), m3.fit(), ma.fit()};
}

}  // namespace suspd::tuning
