// SimDaq: the simulated bench as the card sees it (raw counts and codes), one control period
// of plant per read, scripted faults.
#include "suspd/drivers/sim_daq.hpp"

#include <csignal>

#include <cerrno>
#include <cmath>
#include <ctime>
#include <utility>

namespace suspd::drivers {
namespace {

constexpr std::uint64_t kNoiseSeedSalt = 0x6e6f6973655f6275ULL;  // noise bursts draw apart from the sensors
constexpr std::uint32_t kOutOfRangeJump = 1u << 30;              // Fault::OutOfRange on a counter

void nanosleep_relative(void*, double seconds) {
    if (!(seconds > 0.0)) return;
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(seconds);
    ts.tv_nsec = static_cast<long>((seconds - static_cast<double>(ts.tv_sec)) * 1e9);
    // Relative, restarted with the remainder if a signal interrupts it.
    while (clock_nanosleep(CLOCK_MONOTONIC, 0, &ts, &ts) == EINTR) {
    }
}

int rate_ratio(double plant_hz, double control_hz) {
    if (!(std::isfinite(plant_hz) && std::isfinite(control_hz) && plant_hz > 0.0 && control_hz > 0.0))
        throw DaqError("sim backend: plant_rate_hz and control_rate_hz must be positive");
    const double n = std::round(plant_hz / control_hz);
    if (n < 1.0 || n > 1.0e6)
        throw DaqError("sim backend: plant_rate_hz must be at least control_rate_hz (and at most 1e6 times it)");
    return static_cast<int>(n);
}

}  // namespace

SimDaq::SimDaq(SimDaqConfig cfg, std::shared_ptr<const sim::Road> road)
    : cfg_(std::move(cfg)),
      road_(std::move(road)),
      servo_(cfg_.servo),
      plant_(cfg_.plant),
      accel_(cfg_.sensors, cfg_.control_rate_hz),
      adc_(cfg_.sensors.adc_bits, cfg_.sensors.adc_vmin, cfg_.sensors.adc_vmax),
      dac_(16, -10.0, 10.0),  // the 6229's AO: 16 bits over +-10 V
      noise_rng_(cfg_.sensors.seed ^ kNoiseSeedSalt),
      substeps_(rate_ratio(cfg_.plant_rate_hz, cfg_.control_rate_hz)),
      h_(1.0 / (cfg_.control_rate_hz * substeps_)) {
    if (!road_) throw DaqError("sim backend: no road");
    sleeper_ = nanosleep_relative;
}

void SimDaq::open(const ChannelMap& map) {
    close();
    if (std::string r = check_channel_map(map); !r.empty()) throw DaqError("sim backend: channel map: " + r);
    if (std::string r = check_faults(cfg_.faults, map, adc_.maxdata()); !r.empty())
        throw DaqError("sim backend: " + r);

    // AI slots with the converter's nominal inverse, so Units turns codes back into volts.
    slots_ = make_ai_slots(map);
    slots_.maxdata = adc_.maxdata();
    const double v0 = adc_.volts(0);
    const double lsb = (adc_.volts(adc_.maxdata()) - v0) / static_cast<double>(adc_.maxdata());
    for (int i = 0; i < slots_.count; ++i) slots_.to_volts[static_cast<std::size_t>(i)] = Poly{{v0, lsb, 0.0, 0.0}, 0.0, 1};

    // Initial registers: the configured ones, or a wrap boundary at rest for CounterWrap.
    std::array<std::uint32_t, 2> initial{cfg_.initial_count[0], cfg_.initial_count[1]};
    for (const Fault& f : cfg_.faults) {
        if (f.kind != Fault::Kind::CounterWrap) continue;
        const int k = position_channel(map, f.signal)->counter.counter;
        initial[static_cast<std::size_t>(k)] = f.magnitude == 31.0 ? 0x80000000u : 0u;
    }

    encoder_ = {};
    for (int s = 0; s < kSignals; ++s) {
        const auto sig = static_cast<Signal>(s);
        SignalWiring w{};
        if (const AnalogInput* a = analog_input(map, sig)) {
            w.index = slot_of(slots_, sig);
            w.gain = a->gain;
            w.offset = a->offset;
        } else {
            const CounterInput& c = position_channel(map, sig)->counter;
            w.counter = true;
            w.index = c.counter;
            w.m_per_count = c.m_per_count;
            w.direction = c.direction;
            encoder_[static_cast<std::size_t>(c.counter)].emplace(c.m_per_count, c.direction,
                                                                  initial[static_cast<std::size_t>(c.counter)]);
        }
        wiring_[static_cast<std::size_t>(s)] = w;
    }

    // The run starts again: plant at rest, sensors and noise at their seeds, faults unfired.
    plant_.reset();
    accel_.reset();
    noise_rng_ = sim::Rng(cfg_.sensors.seed ^ kNoiseSeedSalt);
    fault_state_.assign(cfg_.faults.size(), FaultState{});
    jump_ = {0, 0};
    prev_raw_ = {};
    have_prev_ = false;
    first_read_ = true;
    stalled_ = false;
    plant_ok_ = true;
    bad_state_ = nullptr;

    valve_stage_ = ValveStage(map.valve, cfg_.control_rate_hz);
    valve_ = plant_.state().uv;
    // The road servo at rest at 0 m (the card writes its rest code at open).
    servo_on_ = map.road_servo.enabled && cfg_.use_servo;
    road_stage_ = RoadStage(map.road_servo);
    road_rest_v_ = servo_on_ ? dac_.volts(dac_.code(road_stage_.volts(0.0))) : 0.0;  // unchecked unless enabled
    servo_.reset(0.0, 0.0);
    open_ = true;
    (void)safe();  // as the card does at the end of open()
}

void SimDaq::close() noexcept {
    if (!open_) return;
    (void)safe();
    open_ = false;
}

double SimDaq::true_value(int signal, double acc_volts) const noexcept {
    switch (static_cast<Signal>(signal)) {
        case Signal::Chassis: return plant_.state().x1;
        case Signal::Wheel: return plant_.state().x3;
        case Signal::Road: return road().zr(plant_.time());
        case Signal::Accel: return acc_volts;  // already volts: the sensor model made them
    }
    return 0.0;
}

void SimDaq::apply_faults(double t, std::array<std::uint32_t, kSignals>& raw) noexcept {
    const std::uint32_t nan_code = adc_.maxdata() + 1u;  // check_faults keeps this above maxdata
    for (std::size_t i = 0; i < cfg_.faults.size(); ++i) {
        const Fault& f = cfg_.faults[i];
        if (f.kind != Fault::Kind::CounterJump || fault_state_[i].fired || t < f.start) continue;
        fault_state_[i].fired = true;
        const SignalWiring& w = wiring_[static_cast<std::size_t>(f.signal)];
        jump_[static_cast<std::size_t>(w.index)] += static_cast<std::int64_t>(std::llround(f.magnitude));
    }
    for (int s = 0; s < kSignals; ++s) {
        const SignalWiring& w = wiring_[static_cast<std::size_t>(s)];
        if (w.counter) raw[static_cast<std::size_t>(s)] += static_cast<std::uint32_t>(jump_[static_cast<std::size_t>(w.index)]);
    }
    // Then the ones that replace or offset a value while active; Stuck last, so it repeats
    // exactly what the previous tick handed over.
    for (const Fault& f : cfg_.faults) {
        if (!f.active(t)) continue;
        const auto s = static_cast<std::size_t>(f.signal);
        const SignalWiring& w = wiring_[s];
        switch (f.kind) {
            case Fault::Kind::OutOfRange: raw[s] = w.counter ? raw[s] + kOutOfRangeJump : adc_.maxdata(); break;
            case Fault::Kind::NanCode: if (!w.counter) raw[s] = nan_code; break;
            default: break;
        }
    }
    for (const Fault& f : cfg_.faults) {
        if (f.kind == Fault::Kind::Stuck && f.active(t) && have_prev_) {
            const auto s = static_cast<std::size_t>(f.signal);
            raw[s] = prev_raw_[s];
        }
    }
}

Status SimDaq::read(RawInputs& out) noexcept {
    if (!open_) return Status::NotOpen;
    if (!plant_ok_) return Status::ReadError;
    if (!first_read_) {
        // One control period: N RK4 substeps with the valve held at what was last applied.
        for (int i = 0; i < substeps_; ++i) {
            if (!plant_.step(valve_, h_, road())) {
                plant_ok_ = false;
                bad_state_ = plant_.nonfinite_state();
                return Status::ReadError;
            }
            if (observer_ != nullptr) observer_(observer_ctx_, plant_, valve_);
        }
    }
    first_read_ = false;
    const double t = plant_.time();

    bool read_error = false;
    for (std::size_t i = 0; i < cfg_.faults.size(); ++i) {
        const Fault& f = cfg_.faults[i];
        if (!f.active(t)) continue;
        if (f.kind == Fault::Kind::ReadError) read_error = true;
        if (f.kind == Fault::Kind::LateTick && !fault_state_[i].fired) {
            fault_state_[i].fired = true;
            if (sleeper_ != nullptr) sleeper_(sleeper_ctx_, f.magnitude);  // the only blocking call
        }
        if (f.kind == Fault::Kind::Crash) ::raise(SIGSEGV);  // as a wild pointer in the loop would
    }

    // Sample every sensor every tick (the accelerometer's filter and noise run on whatever
    // happens to the reading), noise bursts added in engineering units before conversion.
    const double acc_v = accel_.volts(plant_.outputs().acc);
    std::array<std::uint32_t, kSignals> raw{};
    for (int s = 0; s < kSignals; ++s) {
        const SignalWiring& w = wiring_[static_cast<std::size_t>(s)];
        double noise = 0.0;
        for (const Fault& f : cfg_.faults)
            if (f.kind == Fault::Kind::NoiseBurst && static_cast<int>(f.signal) == s && f.active(t))
                noise += f.magnitude * noise_rng_.gaussian();
        const double x = true_value(s, acc_v);
        if (w.counter) {
            raw[static_cast<std::size_t>(s)] = encoder_[static_cast<std::size_t>(w.index)]->counts(x + noise);
        } else {
            // Units: value = gain * volts + offset, so the sensor puts out (value - offset) / gain.
            const double volts = s == static_cast<int>(Signal::Accel) ? x + noise / w.gain : (x + noise - w.offset) / w.gain;
            raw[static_cast<std::size_t>(s)] = adc_.code(volts);
        }
    }
    apply_faults(t, raw);
    prev_raw_ = raw;
    have_prev_ = true;
    if (read_error) return Status::ReadError;

    out.counter = {0, 0};
    out.ai = {};
    for (int s = 0; s < kSignals; ++s) {
        const SignalWiring& w = wiring_[static_cast<std::size_t>(s)];
        if (w.index < 0) continue;
        if (w.counter) out.counter[static_cast<std::size_t>(w.index)] = raw[static_cast<std::size_t>(s)];
        else out.ai[static_cast<std::size_t>(w.index)] = raw[static_cast<std::size_t>(s)];
    }
    out.t_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
    return Status::Ok;
}

bool SimDaq::valve_stuck(double t) const noexcept {
    for (const Fault& f : cfg_.faults)
        if (f.kind == Fault::Kind::ValveStuck && f.active(t)) return true;
    return false;
}

void SimDaq::drive(double volts) noexcept {
    // Through the DAC: the plant sees the quantised voltage, as the regulator would.
    const double q = dac_.volts(dac_.code(volts));
    valve_stage_.written(q);
    if (!valve_stuck(plant_.time())) valve_ = q;
}

Status SimDaq::write(double valve_volts) noexcept {
    if (!open_) return Status::NotOpen;
    drive(valve_stage_.command(valve_volts));  // non-finite -> the safe voltage
    return Status::Ok;
}

Status SimDaq::write_outputs(double valve_volts, double road_m) noexcept {
    if (!open_) return Status::NotOpen;
    if (!servo_on_) return write(valve_volts);
    drive(valve_stage_.command(valve_volts));
    const double z = road_stage_.command(road_m);  // the card's limits: stroke, non-finite holds
    road_stage_.written(z);
    // Through the AO's DAC, relative to the rest code (the plate's 0 m); check_channel_map
    // keeps the whole stroke inside +-10 V, so the code is never clamped.
    const double volts = dac_.volts(dac_.code(road_stage_.volts(z)));
    // The command takes effect now, at a substep boundary: the plate's position is continuous
    // there, so the plant's cached zr at its next step's start stays right.
    const double t = plant_.time();
    bool stall = false;
    for (const Fault& f : cfg_.faults) stall = stall || (f.kind == Fault::Kind::ServoStall && f.active(t));
    if (stall && !stalled_) stall_m_ = servo_.zr(t);  // a jammed drive: the plate stops where it is
    stalled_ = stall;
    servo_.command(t, stall ? stall_m_ : (volts - road_rest_v_) / road_stage_.volts_per_m());
    return Status::Ok;
}

Status SimDaq::safe() noexcept {
    if (!open_) return Status::NotOpen;
    drive(valve_stage_.safe());
    return Status::Ok;
}

}  // namespace suspd::drivers
