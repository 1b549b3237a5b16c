// The one definition of the gain set: every field of Gains with its key, type, unit, bounds
// and help. The config reader, the overrides, the daemon's JSON and event texts and
// `suspctl gains set --help` all come from this table. Pure data: no I/O, no allocation.
#pragma once
#include <cstddef>
#include <span>
#include <string_view>

#include "suspd/control/types.hpp"

namespace suspd::control {

enum class GainType { Number, Flag, Choice };

struct GainField {
    const char* key;        // dotted path as in the gains file: "lambda", "adaptive.kappa"
    GainType type;
    const char* unit;       // "1/s", "m/s^2", ...; "" for Flag/Choice
    double lo, hi;          // bounds (Number only)
    bool lo_open, hi_open;  // open ends
    const char* help;       // one line, for `suspctl gains set --help` and docs
    const char* const* choices;  // Choice only: nullptr-terminated names; value = index
    double (*get)(const Gains&) noexcept;   // Flag: 0/1, Choice: index
    void (*set)(Gains&, double) noexcept;
};

// In file order: lambda, eta, v1, v2, switching, phi, d1dot_tau, adaptive.enabled,
// adaptive.kappa, adaptive.leakage, adaptive.eta_min, adaptive.eta_max, valve_tau, valve_k,
// valve_filter_tau.
// \note Real-time safe (returns a view of static data).
std::span<const GainField> gain_fields() noexcept;
// nullptr when no field has this key. \note Real-time safe.
const GainField* find_gain_field(std::string_view key) noexcept;

// "sign" | "sat" — the one place this choice is spelled (the `switching` field's choices).
const char* switching_name(SwitchingKind k) noexcept;
// False (and `out` untouched) for anything but an exact name.
bool parse_switching(std::string_view s, SwitchingKind& out) noexcept;

// Number of names in a Choice field (0 for other types).
std::size_t choice_count(const GainField& f) noexcept;
// True when `v` is a legal value of `f`: finite and inside the bounds (Number), 0 or 1
// (Flag), an index into the choices (Choice). \note Real-time safe.
bool gain_value_ok(const GainField& f, double v) noexcept;
// The first field of `g` outside its bounds, or nullptr. Complements check_gains() (Eq. 31
// and the cross-field rules) with the table's upper bounds. \note Real-time safe.
const GainField* first_out_of_bounds(const Gains& g) noexcept;

}  // namespace suspd::control
