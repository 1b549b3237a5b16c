// The gain table (gain_table.hpp). Upper bounds come from the bench model (MODEL.md §2, §4,
// Table 1): g = Aas kin / ms0 = 0.0047 * 6e4 / 30 = 9.4 (m/s^2)/V, and the valve's +-5 V
// about its bias give an authority of g * 5 V ~ 47 m/s^2. A gain far beyond what that
// authority, the 1 kHz loop or the rattle space (xR = 0.04 m) can use is a typo, not a tune.
#include "suspd/control/gain_table.hpp"

#include <array>
#include <cmath>

namespace suspd::control {

namespace {

// Index order of the `switching` choice: the default (the boundary layer) first, so that
// "allowed: sat, sign" reads as it always has.
constexpr const char* kSwitchingNames[] = {"sat", "sign", nullptr};

constexpr double switching_index(SwitchingKind k) noexcept { return k == SwitchingKind::Sign ? 1.0 : 0.0; }

constexpr GainField number(const char* key, const char* unit, double lo, double hi, bool lo_open,
                           const char* help, double (*get)(const Gains&) noexcept,
                           void (*set)(Gains&, double) noexcept) noexcept {
    return GainField{key, GainType::Number, unit, lo, hi, lo_open, false, help, nullptr, get, set};
}

constexpr std::array<GainField, 15> kFields{{
    // Eq. (26): on S = 0, e1' = -lambda e1. 200 1/s is a 5 ms time constant (32 Hz), at the
    // 34 Hz wheel-hop mode; its term lambda e2 / g already asks half the authority at 0.1 m/s.
    number("lambda", "1/s", 0.0, 200.0, true, "sliding surface slope, Eq. (26)",
           [](const Gains& g) noexcept { return g.lambda; }, [](Gains& g, double v) noexcept { g.lambda = v; }),
    // Eq. (30): u_n = -eta sw(S) / g. 200 m/s^2 is four times the valve's ~47 m/s^2:
    // anything larger only saturates harder (eta / g = 21 V against a 10 V span).
    number("eta", "m/s^2", 0.0, 200.0, true, "switching gain, Eq. (30)",
           [](const Gains& g) noexcept { return g.eta; }, [](Gains& g, double v) noexcept { g.eta = v; }),
    // Eq. (19): the exact discretisation is stable for any v Ts, but above ~1000 1/s (160 Hz)
    // the observer hands sensor noise straight to u, within a factor 3 of 1 kHz's Nyquist.
    number("v1", "1/s", 0.0, 1000.0, true, "observer gain for d1, Eq. (19)",
           [](const Gains& g) noexcept { return g.v1; }, [](Gains& g, double v) noexcept { g.v1 = v; }),
    number("v2", "1/s", 0.0, 1000.0, true, "observer gain for d2, Eq. (19)",
           [](const Gains& g) noexcept { return g.v2; }, [](Gains& g, double v) noexcept { g.v2 = v; }),
    GainField{"switching", GainType::Choice, "", 0.0, 0.0, false, false,
              "switching function of Eq. (30): sat(S/phi) boundary layer or the paper's sign(S)",
              kSwitchingNames, [](const Gains& g) noexcept { return switching_index(g.switching); },
              [](Gains& g, double v) noexcept {
                  if (v == 0.0 || v == 1.0) g.switching = v == 1.0 ? SwitchingKind::Sign : SwitchingKind::Sat;
              }},
    // |S| on the bench stays below ~1 m/s (0.04 m of rattle space); at 10 m/s sat(S/phi) is
    // already a plain linear gain eta/phi, wider means nothing.
    number("phi", "m/s", 0.0, 10.0, true, "boundary layer width of sat(S/phi)",
           [](const Gains& g) noexcept { return g.phi; }, [](Gains& g, double v) noexcept { g.phi = v; }),
    // Eq. (29): 1 s lags the 0.5 Hz d1 of Eq. (12) by 72 degrees; longer deletes the term.
    number("d1dot_tau", "s", 0.0, 1.0, false, "low-pass on the backward difference of d1hat, Eq. (29); 0: none",
           [](const Gains& g) noexcept { return g.d1dot_tau; },
           [](Gains& g, double v) noexcept { g.d1dot_tau = v; }),
    GainField{"adaptive.enabled", GainType::Flag, "", 0.0, 1.0, false, false,
              "adapt the switching gain: eta' = kappa |S| - leakage (eta - eta_min)", nullptr,
              [](const Gains& g) noexcept { return g.adaptive.enabled ? 1.0 : 0.0; },
              [](Gains& g, double v) noexcept { g.adaptive.enabled = v != 0.0; }},
    // eta' = kappa |S| (m/s^3 over m/s: 1/s^2). 1e4 at |S| = 0.1 m/s climbs 1000 m/s^2 per
    // second, eta_min to a 200 m/s^2 ceiling in 0.2 s: faster is switching, not adapting.
    number("adaptive.kappa", "1/s^2", 0.0, 1e4, false, "adaptation rate of the switching gain",
           [](const Gains& g) noexcept { return g.adaptive.kappa; },
           [](Gains& g, double v) noexcept { g.adaptive.kappa = v; }),
    // 100 1/s is a 10 ms (10-tick) pull back to eta_min: faster pins eta there.
    number("adaptive.leakage", "1/s", 0.0, 100.0, false, "leakage of the adapted gain towards eta_min",
           [](const Gains& g) noexcept { return g.adaptive.leakage; },
           [](Gains& g, double v) noexcept { g.adaptive.leakage = v; }),
    // The adapted gain is an eta: the same (0, 200] m/s^2 as above.
    number("adaptive.eta_min", "m/s^2", 0.0, 200.0, true, "lower bound of the adapted switching gain",
           [](const Gains& g) noexcept { return g.adaptive.eta_min; },
           [](Gains& g, double v) noexcept { g.adaptive.eta_min = v; }),
    number("adaptive.eta_max", "m/s^2", 0.0, 200.0, true, "upper bound of the adapted switching gain (>= eta_min)",
           [](const Gains& g) noexcept { return g.adaptive.eta_max; },
           [](Gains& g, double v) noexcept { g.adaptive.eta_max = v; }),
    // Regulator lag (valve_lag.hpp, docs/valve-lag.md). The issue measured 5-100 ms; 0.5 s
    // (a 0.3 Hz regulator, below the 0.5 Hz d1 of Eq. 12 and the body mode) would need a
    // lead of 0.5 / valve_filter_tau: that is a different valve, not a design lag.
    number("valve_tau", "s", 0.0, 0.5, false,
           "design lag of the pressure regulator, uv' = (u - uv)/valve_tau; 0: Assumption 1, the paper's law",
           [](const Gains& g) noexcept { return g.valve_tau; },
           [](Gains& g, double v) noexcept { g.valve_tau = v; }),
    // The discrete law is exact for any k Ts (the error decays as e^(-k Ts) per tick); 1e4
    // 1/s is dead-beat at 1 kHz already. k acts only after the valve saturated.
    number("valve_k", "1/s", 0.0, 1e4, true, "decay rate of the regulator tracking error after saturation",
           [](const Gains& g) noexcept { return g.valve_k; },
           [](Gains& g, double v) noexcept { g.valve_k = v; }),
    // The compensator's lead is (1 + valve_tau s)/(1 + valve_filter_tau s): at 0.1 s the
    // residual lag is as long as the lag it compensates, nothing is gained.
    number("valve_filter_tau", "s", 0.0, 0.1, false,
           "dynamic-surface filter of the desired regulator voltage; 0: plain backward difference",
           [](const Gains& g) noexcept { return g.valve_filter_tau; },
           [](Gains& g, double v) noexcept { g.valve_filter_tau = v; }),
}};

// A new member of Gains needs a row above (and in check_gains when it has rules of its own).
static_assert(sizeof(Gains) == 120, "Gains changed: update kFields (LP64 layout: 14 doubles, an enum, a bool)");

constexpr bool equal(const char* a, std::string_view b) noexcept { return std::string_view(a) == b; }

}  // namespace

std::span<const GainField> gain_fields() noexcept { return kFields; }

const GainField* find_gain_field(std::string_view key) noexcept {
    for (const GainField& f : kFields)
        if (equal(f.key, key)) return &f;
    return nullptr;
}

const char* switching_name(SwitchingKind k) noexcept {
    return kSwitchingNames[static_cast<std::size_t>(switching_index(k))];
}

bool parse_switching(std::string_view s, SwitchingKind& out) noexcept {
    for (SwitchingKind k : {SwitchingKind::Sat, SwitchingKind::Sign}) {
        if (equal(switching_name(k), s)) {
            out = k;
            return true;
        }
    }
    return false;
}

std::size_t choice_count(const GainField& f) noexcept {
    std::size_t n = 0;
    if (f.type == GainType::Choice && f.choices != nullptr)
        while (f.choices[n] != nullptr) ++n;
    return n;
}

bool gain_value_ok(const GainField& f, double v) noexcept {
    if (!std::isfinite(v)) return false;
    switch (f.type) {
        case GainType::Number:
            return (f.lo_open ? v > f.lo : v >= f.lo) && (f.hi_open ? v < f.hi : v <= f.hi);
        case GainType::Flag: return v == 0.0 || v == 1.0;
        case GainType::Choice: return v >= 0.0 && v == std::floor(v) && v < static_cast<double>(choice_count(f));
    }
    return false;
}

const GainField* first_out_of_bounds(const Gains& g) noexcept {
    for (const GainField& f : kFields)
        if (!gain_value_ok(f, f.get(g))) return &f;
    return nullptr;
}

}  // namespace suspd::control
