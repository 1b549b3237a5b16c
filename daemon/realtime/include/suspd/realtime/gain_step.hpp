// How far the gains may move in one step while the loop is ARMED. The SMC's effort grows
// with lambda and eta (Eqs. 28-30) and the observer's bandwidth with v1, v2 (Eq. 19): one
// change by a large factor swings the valve rail to rail before the supervisor's saturation
// limit trips. So an armed change keeps each gain within a factor of kMaxArmedGainFactor of
// its value in force and keeps the switching law; larger changes are refused (disarm first,
// or go in steps, each of which the loop then settles from). Refusing, rather than ramping,
// keeps what is in force exactly what was asked for and recorded.
#pragma once
#include "suspd/control/types.hpp"

namespace suspd::daemon {

inline constexpr double kMaxArmedGainFactor = 2.0;

// nullptr if `to` may replace `from` while armed; else why not (a static string).
// \note Real-time: pure, no allocation.
const char* armed_gain_step(const control::Gains& from, const control::Gains& to) noexcept;

}  // namespace suspd::daemon
