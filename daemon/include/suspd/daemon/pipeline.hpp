// Everything between the DAQ and the valve, assembled once from configuration: the one
// definition the daemon, the sim runner and the tests share.
#pragma once
#include <array>
#include <memory>

#include "suspd/config/scenario.hpp"
#include "suspd/config/supervisor_limits.hpp"
#include "suspd/control/estimator.hpp"
#include "suspd/control/types.hpp"
#include "suspd/daemon/supervisor.hpp"
#include "suspd/daemon/tick.hpp"
#include "suspd/drivers/channel_map.hpp"
#include "suspd/drivers/daq.hpp"
#include "suspd/drivers/sim_daq.hpp"
#include "suspd/drivers/units.hpp"

namespace suspd::daemon {

struct PipelineSpec {
    double rate_hz = 1000.0;
    bool zero = true;  // zero the sensors at rest (channel map's zero_samples) before arming
    control::EstimatorParams estimator{};
    SupervisorLimits supervisor{};
    control::DesignModel model{};
    control::Gains gains{};
};

class Pipeline {
public:
    // \note Not real-time safe: allocates every part once. `daq` is open; the valve
    // range the controllers saturate to is the channel map's.
    Pipeline(drivers::Daq& daq, const drivers::ChannelMap& map, const PipelineSpec& spec);
    Pipeline(const Pipeline&) = delete;
    Pipeline& operator=(const Pipeline&) = delete;

    Tick& tick() noexcept { return tick_; }
    control::Controller* controller(control::ControllerKind k) noexcept {
        return owned_[static_cast<std::size_t>(k)].get();
    }
    std::array<control::Controller*, 3> controllers() noexcept;
    drivers::Units& units() noexcept { return units_; }

private:
    drivers::Units units_;
    control::StateEstimator est_;
    Supervisor sup_;
    Tick tick_;
    std::array<std::unique_ptr<control::Controller>, 3> owned_;
};

// The simulated DAQ's configuration for a scenario, ticking at `control_rate_hz`.
drivers::SimDaqConfig sim_daq_config(const config::Scenario& sc, double control_rate_hz);

}  // namespace suspd::daemon
