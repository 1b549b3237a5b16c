// Construction-time validation shared by the room's constructors (private header).
#pragma once
#include <cmath>
#include <stdexcept>
#include <string>

namespace suspd::control::detail {

// Throws std::invalid_argument("<what>: <why>") when a check_*() returned a message.
// \note Not real-time safe (constructors only).
inline void require(const char* why, const char* what) {
    if (why != nullptr) throw std::invalid_argument(std::string(what) + ": " + why);
}

inline const char* check_period(double Ts) noexcept {
    return (std::isfinite(Ts) && Ts > 0.0) ? nullptr : "the period Ts must be finite and > 0";
}

}  // namespace suspd::control::detail
