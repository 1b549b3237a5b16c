// The safety limits a user sets (config `supervisor:`); the daemon's Supervisor enforces them.
#pragma once

namespace suspd::config {

struct SupervisorLimits {
    bool enabled = true;               // false: only non-finite values and DAQ errors fault
    double rattle_space = 0.04;        // m, xR
    double deflection_frac = 0.9;      // fault beyond this fraction of xR
    double acc_limit = 40.0;           // m/s^2
    double position_limit = 0.1;       // m, plausible band of every position
    int stuck_ticks = 500;             // identical raw accelerometer code this long while armed
    int max_consecutive_overruns = 10;
    int max_saturated_ticks = 2000;    // valve at a rail this long while armed
    int max_daq_errors = 1;            // consecutive DAQ errors tolerated (1: the first faults)
};

}  // namespace suspd::config
