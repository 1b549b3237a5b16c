// The gain set as one line of text, from the gain table (control/gain_table.hpp).
#pragma once
#include <string>

#include "suspd/control/gain_table.hpp"

namespace suspd::config {

// Every field in table order, "key=value" separated by single spaces: numbers as %g,
// flags true/false, choices by name, e.g. "lambda=10 eta=20 v1=2 v2=2 switching=sat
// phi=0.1 d1dot_tau=0.01 adaptive.enabled=false adaptive.kappa=50 ...". For event texts
// and logs; `apply_gain_overrides` accepts the same pairs back (%g keeps 6 digits).
std::string gains_summary(const control::Gains& g);
// "lambda=12 eta=15": only the fields whose value differs between `from` and `to`, with
// their new values, in table order; "unchanged" when none does. For gain-change events.
std::string gains_change_text(const control::Gains& from, const control::Gains& to);
// One field as "key=value", formatted as above.
std::string gain_text(const control::GainField& f, double value);
// A double in its shortest round-trip form ("15", "0.35", "1e-05"): what every file or
// event text suspd writes uses, so reading it back gives the exact double.
std::string number_text(double v);

}  // namespace suspd::config

namespace suspd::config {

// A whole gains file (the schema `load_gains_file`, `suspd run`'s gains_file and
// `suspctl gains load` read): every field of the table, numbers in shortest round-trip form,
// so loading it gives back `g` exactly. `comment` lines (split at '\n') go first as "# ...".
std::string gains_file_text(const control::Gains& g, const std::string& comment);

}  // namespace suspd::config
