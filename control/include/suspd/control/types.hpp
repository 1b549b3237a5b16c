// Shared plain types of the control law (MODEL.md §4). No I/O, no allocation.
#pragma once

namespace suspd::control {

enum class ControllerKind { Passive, Smc, SmcNdob };
enum class SwitchingKind { Sign, Sat };

// Design model, Eqs. (16)-(18): x1' = x2 + d1, x2' = f(x) + g*u + d2,
// f(x) = -ks*x1/ms0, g = Aas*kin/ms0, u the deviation from the bias voltage u0.
struct DesignModel {
    double ms0 = 30.0;     // kg, nominal sprung mass (Table 1)
    double ks = 26140.0;   // N/m, mechanical springs (Table 1)
    double Aas = 0.0047;   // m^2, air-spring effective area (Table 1)
    double kin = 6.0e4;    // Pa/V, regulator gain (MODEL.md §2, not in Table 1)
    constexpr double f(double x1) const noexcept { return -ks * x1 / ms0; }
    constexpr double g() const noexcept { return Aas * kin / ms0; }
};

// The valve as the controller sees it: saturating input u in [u_min, u_max] V, bias u0.
struct ValveRange {
    double u_min = 0.0;
    double u_max = 10.0;
    double u0 = 5.0;
};

// Optional adaptive switching gain: eta' = kappa*|S| - leakage*(eta - eta_min), clamped.
struct AdaptiveGain {
    bool enabled = false;
    double kappa = 50.0;     // 1/s^2: (m/s^2 per s) per m/s of |S|
    double leakage = 0.5;    // 1/s
    double eta_min = 5.0;    // m/s^2
    double eta_max = 60.0;   // m/s^2
};

// Gains of Section 4.1 and the switching choice. Eq. (31): lambda, v, eta > 0. Keys, units,
// bounds and help of every field: gain_table.hpp (add a field there too).
struct Gains {
    double lambda = 10.0;   // 1/s, sliding surface slope, Eq. (26)
    double eta = 20.0;      // m/s^2, switching gain, Eq. (30)
    double v1 = 2.0;        // 1/s, observer gain for d1, Eq. (19)
    double v2 = 2.0;        // 1/s, observer gain for d2, Eq. (19)
    SwitchingKind switching = SwitchingKind::Sat;
    double phi = 0.1;       // m/s, boundary layer width for sat(S/phi)
    double d1dot_tau = 0.01;  // s, low-pass on the backward difference of d1hat (Eq. 29)
    AdaptiveGain adaptive{};
    // Regulator-lag compensation (valve_lag.hpp, docs/valve-lag.md): the design model's
    // regulator lag uv' = (u - uv)/valve_tau. 0: Assumption 1 (P = kin u at once), the
    // paper's law bit for bit.
    double valve_tau = 0.0;          // s, design lag of the pressure regulator
    double valve_k = 20.0;           // 1/s, decay rate of the valve tracking error z = uv^ - uv_f
    double valve_filter_tau = 0.01;  // s, dynamic-surface filter of the desired voltage uv*
};

// Returns nullptr when the gains satisfy Eq. (31) and are usable, else a static
// message naming the offending gain. Pure; safe to call anywhere.
const char* check_gains(const Gains& g) noexcept;
// Same contract for the valve (finite, u_min < u_max, u0 inside) and the design model
// (finite, ms0 > 0, ks >= 0, g() > 0: the control law divides by g).
const char* check_valve_range(const ValveRange& v) noexcept;
const char* check_design_model(const DesignModel& m) noexcept;

// Reference trajectory (xd, its first and second derivative), Eq. (27).
struct Reference {
    double xd = 0.0;
    double xd_dot = 0.0;
    double xd_ddot = 0.0;
};

// \note Real-time: one tick's input to a controller.
struct ControlInput {
    double x1 = 0.0;         // m, chassis position (estimated)
    double x2 = 0.0;         // m/s, chassis velocity (estimated)
    double u_applied = 5.0;  // V, the voltage actually applied over the last tick (saturated)
    Reference ref{};
};

// \note Real-time: one tick's output.
struct ControlOutput {
    double u_cmd = 5.0;     // V, u0 + u clamped to the valve range
    double u_raw = 5.0;     // V, u0 + u before the clamp
    bool saturated = false;
    double S = 0.0;         // sliding variable, Eq. (26) (or S = lambda e1 + e2 for SMC)
    double d1hat = 0.0;     // m/s, Eq. (19)
    double d2hat = 0.0;     // m/s^2, Eq. (19)
    double eta = 0.0;       // switching gain in use (adaptive or fixed)
    bool ok = true;         // false: a non-finite value appeared; state not committed, u_cmd = u0
};

// One small interface for passive, SMC and SMC-NDOB.
class Controller {
public:
    virtual ~Controller() = default;
    virtual ControllerKind kind() const noexcept = 0;
    // \note Real-time safe. Re-initialise internal state at the given measured state
    // (for the NDOB: h(0) = -v x(0), so d1hat(0) = d2hat(0) = 0).
    virtual void reset(const ControlInput& in) noexcept = 0;
    // \note Real-time: part of the loop tick. Never allocates, never throws; a
    // non-finite intermediate leaves the internal state as it was and returns ok = false.
    virtual ControlOutput update(const ControlInput& in) noexcept = 0;
    // \note Real-time safe (copies scalars). Caller validates with check_gains() first.
    virtual void set_gains(const Gains& g) noexcept = 0;
    virtual const Gains& gains() const noexcept = 0;
};

const char* to_string(ControllerKind k) noexcept;   // "passive", "smc", "smc-ndob"
bool parse_controller_kind(const char* s, ControllerKind& out) noexcept;

}  // namespace suspd::control
