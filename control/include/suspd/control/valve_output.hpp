// The controller's output stage: u0 + u clamped to the valve's range (MODEL.md §4 "Output").
#pragma once
#include "suspd/control/types.hpp"

namespace suspd::control {

// \note Real-time safe. u_raw is u0 + u, already finite.
constexpr ControlOutput valve_output(double u_raw, const ValveRange& v) noexcept {
    ControlOutput o;
    o.u_raw = u_raw;
    o.saturated = u_raw > v.u_max || u_raw < v.u_min;
    o.u_cmd = u_raw > v.u_max ? v.u_max : (u_raw < v.u_min ? v.u_min : u_raw);
    return o;
}

// What a controller returns when a tick produced a non-finite value: the bias voltage,
// ok = false. \note Real-time safe.
constexpr ControlOutput failed_output(const ValveRange& v) noexcept {
    ControlOutput o;
    o.u_cmd = v.u0;
    o.u_raw = v.u0;
    o.ok = false;
    return o;
}

}  // namespace suspd::control
