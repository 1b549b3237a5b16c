// The simulated bench behind the Daq interface: the sim plant, road and sensor models hand
// back raw data exactly as the card would (32-bit counters, ADC codes), with fault injection.
// Each read() advances the plant by exactly one control period, so a run is deterministic
// whether the loop sleeps or runs flat out.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "suspd/drivers/daq.hpp"
#include "suspd/drivers/sim_faults.hpp"
#include "suspd/drivers/valve_stage.hpp"
#include "suspd/sim/plant.hpp"
#include "suspd/sim/road.hpp"
#include "suspd/sim/sensors.hpp"

namespace suspd::drivers {

struct SimDaqConfig {
    sim::PlantParams plant{};
    sim::SensorParams sensors{};   // the accelerometer, the ADC (bits, range), seeds
    double plant_rate_hz = 10000;  // RK4 substeps per second
    double control_rate_hz = 1000; // reads per second of sim time
    std::vector<Fault> faults;
    std::uint32_t initial_count[2] = {0, 0};  // counter registers at rest (CounterWrap overrides)
};

class SimDaq final : public Daq {
public:
    // Called after every plant substep with the voltage the plant was driven with.
    using TruthObserver = void (*)(void* ctx, const sim::Plant& plant, double valve_v);
    // How read() waits for a LateTick (default: clock_nanosleep, relative, CLOCK_MONOTONIC).
    using Sleeper = void (*)(void* ctx, double seconds);

    // \note Not real-time safe. Throws DaqError on bad rates or a null road (and the plant's
    // std::invalid_argument on nonsense plant parameters).
    SimDaq(SimDaqConfig cfg, std::shared_ptr<const sim::Road> road);

    const char* backend() const noexcept override { return "sim"; }

    // \note Not real-time safe. Validates the map (check_channel_map) and the faults, builds
    // the AI slots (the ADC's nominal inverse) and the encoders, puts the plant back to rest
    // at t = 0, then writes the safe voltage. Each open() starts the same run again.
    void open(const ChannelMap& map) override;
    void close() noexcept override;
    const AiSlots& ai_slots() const noexcept override { return slots_; }

    // \note Real-time: advances the plant one control period (not on the first read after
    // open), then samples every sensor. ReadError while a ReadError fault is active, and for
    // good once the plant has blown up (plant_ok() false).
    Status read(RawInputs& out) noexcept override;
    // \note Real-time: the ValveStage (range clamp, the map's slew limit per control period,
    // non-finite -> safe), then DAC quantisation.
    Status write(double valve_volts) noexcept override;
    // \note Real-time and async-exit safe.
    Status safe() noexcept override;
    // The quantised voltage last written to the (simulated) AO channel.
    double last_written() const noexcept override { return valve_stage_.last(); }
    bool valve_clamped() const noexcept override { return valve_stage_.clamped(); }
    const ValveStage& valve_stage() const noexcept { return valve_stage_; }

    void set_truth_observer(TruthObserver f, void* ctx) noexcept {
        observer_ = f;
        observer_ctx_ = ctx;
    }
    void set_sleeper(Sleeper f, void* ctx) noexcept {
        sleeper_ = f;
        sleeper_ctx_ = ctx;
    }

    const sim::Plant& plant() const noexcept { return plant_; }
    double time() const noexcept { return plant_.time(); }  // s of sim time
    int substeps_per_tick() const noexcept { return substeps_; }
    double period() const noexcept { return 1.0 / cfg_.control_rate_hz; }
    // The voltage the plant is driven with (differs from last_written() under ValveStuck).
    double valve_applied() const noexcept { return valve_; }
    bool plant_ok() const noexcept { return plant_ok_; }
    // nullptr while the plant is fine, else the state that became non-finite ("x1".."uv").
    const char* nonfinite_state() const noexcept { return plant_ok_ ? nullptr : bad_state_; }
    const SimDaqConfig& config() const noexcept { return cfg_; }

private:
    static constexpr int kSignals = 4;  // chassis, wheel, road, accel

    struct SignalWiring {
        bool counter = false;
        int index = -1;       // counter number, or AI slot
        double gain = 1.0;    // analog: engineering units per volt
        double offset = 0.0;
        double m_per_count = 1.0;
        int direction = 1;
    };
    struct FaultState {
        bool fired = false;   // CounterJump, LateTick: their one-time action has happened
    };

    double true_value(int signal, double acc_volts) const noexcept;
    void apply_faults(double t, std::array<std::uint32_t, kSignals>& raw) noexcept;
    bool valve_stuck(double t) const noexcept;
    void drive(double volts) noexcept;

    SimDaqConfig cfg_;
    std::shared_ptr<const sim::Road> road_;
    sim::Plant plant_;
    sim::Accelerometer accel_;
    sim::Converter adc_, dac_;
    sim::Rng noise_rng_;
    int substeps_ = 1;
    double h_ = 1.0e-4;

    bool open_ = false;
    bool first_read_ = true;
    bool plant_ok_ = true;
    const char* bad_state_ = nullptr;
    AiSlots slots_{};
    std::array<SignalWiring, kSignals> wiring_{};
    std::array<std::optional<sim::Encoder>, 2> encoder_{};
    std::vector<FaultState> fault_state_;
    std::array<std::int64_t, 2> jump_{};  // counts added by CounterJump so far
    std::array<std::uint32_t, kSignals> prev_raw_{};
    bool have_prev_ = false;

    ValveStage valve_stage_{};  // last(): quantised, last written
    double valve_ = 0.0;        // what the plant is driven with

    TruthObserver observer_ = nullptr;
    void* observer_ctx_ = nullptr;
    Sleeper sleeper_ = nullptr;
    void* sleeper_ctx_ = nullptr;
};

}  // namespace suspd::drivers
