// Everything between the DAQ and the valve, assembled once from configuration: the one
// definition the daemon, the sim runner and the tests share.
#pragma once
#include <array>
#include <memory>
#include <optional>

#include "suspd/config/daemon_config.hpp"
#include "suspd/config/scenario.hpp"
#include "suspd/config/supervisor_limits.hpp"
#include "suspd/control/estimator.hpp"
#include "suspd/control/types.hpp"
#include "suspd/drivers/channel_map.hpp"
#include "suspd/drivers/daq.hpp"
#include "suspd/drivers/units.hpp"
#include "suspd/realtime/road_shaper.hpp"
#include "suspd/realtime/supervisor.hpp"
#include "suspd/realtime/tick.hpp"

namespace suspd::daemon {

struct PipelineSpec {
    double rate_hz = 1000.0;
    bool zero = true;  // zero the sensors at rest (channel map's zero_samples) before arming
    control::EstimatorParams estimator{};
    SupervisorLimits supervisor{};
    control::DesignModel model{};
    control::Gains gains{};
    control::ControllerKind controller = control::ControllerKind::SmcNdob;  // selected at start
};

// The daemon's pipeline: its rate, estimator, supervisor, design model, gains, controller.
PipelineSpec pipeline_spec(const config::DaemonConfig& cfg);
// An offline study of a scenario: it starts at rest with known counts (no zeroing) and runs
// to the end (supervisor limits off; non-finite values still latch FAULT).
PipelineSpec pipeline_spec(const config::Scenario& sc, control::ControllerKind kind);

class Pipeline {
public:
    // \note Not real-time safe: allocates every part once. `daq` is open; the valve
    // range the controllers saturate to is the channel map's. With a road servo in the map
    // that the DAQ drives (has_road_servo()), the tick commands it through a RoadShaper and
    // the supervisor judges its following error.
    Pipeline(drivers::Daq& daq, const drivers::ChannelMap& map, const PipelineSpec& spec);
    Pipeline(const Pipeline&) = delete;
    Pipeline& operator=(const Pipeline&) = delete;

    Tick& tick() noexcept { return tick_; }
    drivers::Daq& daq() noexcept { return daq_; }
    drivers::Units& units() noexcept { return units_; }
    double rate_hz() const noexcept { return rate_hz_; }
    control::Controller* controller(control::ControllerKind k) noexcept {
        return owned_[static_cast<std::size_t>(k)].get();
    }
    // \note Real-time safe. The selection lives in the tick; the gains in the controllers,
    // every controller taking the same set (validated by the caller).
    void select(control::ControllerKind k) noexcept { tick_.set_controller(controller(k)); }
    control::ControllerKind selected() const noexcept { return tick_.controller()->kind(); }
    void set_gains(const control::Gains& g) noexcept;
    const control::Gains& gains() const noexcept { return owned_[0]->gains(); }
    // The road servo's shaper, or null when the road is not commanded.
    const RoadShaper* road() const noexcept { return road_ ? &*road_ : nullptr; }

private:
    drivers::Daq& daq_;
    double rate_hz_;
    drivers::Units units_;
    control::StateEstimator est_;
    Supervisor sup_;
    std::optional<RoadShaper> road_;
    Tick tick_;
    std::array<std::unique_ptr<control::Controller>, 3> owned_;
};

}  // namespace suspd::daemon
