// The simulated bench behind the Daq interface: the sim plant, road and sensor models hand
// back raw data exactly as the card would (32-bit counters, ADC codes), with fault injection.
// Each read() advances the plant by exactly one control period, so a run is deterministic
// whether the loop sleeps or runs flat out. With a road servo in the map, the road plate is
// not the given road but a servo model (sim::ServoRoad) that follows what write_outputs()
// commands, as the bench's plate follows the card's second AO channel.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "suspd/drivers/daq.hpp"
#include "suspd/drivers/road_stage.hpp"
#include "suspd/drivers/sim_faults.hpp"
#include "suspd/drivers/valve_stage.hpp"
#include "suspd/sim/plant.hpp"
#include "suspd/sim/road.hpp"
#include "suspd/sim/sensors.hpp"
#include "suspd/sim/servo.hpp"

namespace suspd::drivers {

struct SimDaqConfig {
    sim::PlantParams plant{};
    sim::SensorParams sensors{};   // the accelerometer, the ADC (bits, range), seeds
    double plant_rate_hz = 10000;  // RK4 substeps per second
    double control_rate_hz = 1000; // reads per second of sim time
    std::vector<Fault> faults;
    std::uint32_t initial_count[2] = {0, 0};  // counter registers at rest (CounterWrap overrides)
    sim::ServoParams servo{};      // the road plate's position loop (used when the map has a road servo)
    bool use_servo = true;         // false: the given road plays whatever the map says (no road servo)
};

class SimDaq final : public Daq {
public:
    // Called after every plant substep with the voltage the plant was driven with.
    using TruthObserver = void (*)(void* ctx, const sim::Plant& plant, double valve_v);
    // How read() waits for a LateTick (default: clock_nanosleep, relative, CLOCK_MONOTONIC).
    using Sleeper = void (*)(void* ctx, double seconds);

    // \note Not real-time safe. Throws DaqError on bad rates or a null road (and the plant's
    // and the servo's std::invalid_argument on nonsense plant or servo parameters). The road
    // is required even though a map with a road servo (known only at open()) leaves it unused.
    SimDaq(SimDaqConfig cfg, std::shared_ptr<const sim::Road> road);
    // The plant keeps the address of the road it was stepped with (the servo, a member): no
    // copies or moves.
    SimDaq(const SimDaq&) = delete;
    SimDaq& operator=(const SimDaq&) = delete;

    const char* backend() const noexcept override { return "sim"; }

    // \note Not real-time safe. Validates the map (check_channel_map) and the faults, builds
    // the AI slots (the ADC's nominal inverse) and the encoders, puts the plant back to rest
    // at t = 0 (and the road servo, if the map has one, at rest at 0 m), then writes the safe
    // voltage. Each open() starts the same run again.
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
    // \note Real-time: write() for the valve, then the road command through the card's limits
    // (RoadStage: clamped to the stroke, non-finite holds the last) and the AO's 16-bit DAC
    // (offset_v + volts_per_m * m quantised, back to metres; the rest code is 0 m, where the
    // bench zeroes its road encoder), handed to the servo at the current plant time. Without
    // a road servo: write().
    Status write_outputs(double valve_volts, double road_m) noexcept override;
    // \note Real-time and async-exit safe. Leaves the road servo's command alone.
    Status safe() noexcept override;
    bool has_road_servo() const noexcept override { return servo_on_; }
    // m, the command after the stroke clamp (before the DAC: servo().last_command() is after).
    double last_road() const noexcept override { return road_stage_.last(); }
    const RoadStage& road_stage() const noexcept { return road_stage_; }
    // The road plate's servo model (at rest and unused without a road servo in the map).
    const sim::ServoRoad& servo() const noexcept { return servo_; }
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
    // The road the plant rides on: the servo's plate, or the given road.
    const sim::Road& road() const noexcept {
        return servo_on_ ? static_cast<const sim::Road&>(servo_) : *road_;
    }

    SimDaqConfig cfg_;
    std::shared_ptr<const sim::Road> road_;
    sim::ServoRoad servo_;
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

    bool servo_on_ = false;     // the map has a road servo: the plant rides on servo_
    bool stalled_ = false;      // a ServoStall fault holds the plate at stall_m_
    double stall_m_ = 0.0;
    RoadStage road_stage_{};
    double road_rest_v_ = 0.0;  // V, the DAC's quantised rest voltage (0 m)

    TruthObserver observer_ = nullptr;
    void* observer_ctx_ = nullptr;
    Sleeper sleeper_ = nullptr;
    void* sleeper_ctx_ = nullptr;
};

}  // namespace suspd::drivers
