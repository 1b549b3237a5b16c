// The safety limits a user sets (config `supervisor:`); the daemon's Supervisor enforces them.
#pragma once

namespace suspd::config {

struct SupervisorLimits {
    bool enabled = true;               // false: only non-finite values and DAQ errors fault
    double rattle_space = 0.04;        // m, xR
    double deflection_frac = 0.9;      // fault beyond this fraction of xR
    double acc_limit = 40.0;           // m/s^2
    double position_limit = 0.1;       // m, plausible band of every position
    // Durations are in seconds, so a limit means the same at any loop rate.
    double stuck_s = 0.5;              // identical raw accelerometer code this long while armed (0: off)
    int max_consecutive_overruns = 10;
    double max_saturated_s = 2.0;      // valve at a rail this long while armed (0: off)
    double max_gap_s = 0.005;          // a gap between two ticks longer than this while armed faults
    int max_daq_errors = 1;            // consecutive DAQ errors tolerated (1: the first faults)
};

}  // namespace suspd::config
