// The plant figures the ride metrics are normalised by (Eqs. A.1, A.2): the rattle space
// and the tyre. One answer for the report (from a recording's config) and the live
// telemetry (from the running daemon's), so the page's figures are the report's.
#pragma once
#include <string>

#include "suspd/config/daemon_config.hpp"

namespace suspd::config {

struct MetricPlant {
    double xR = 0.04;                       // m, rattle space
    double kt = 0.0, ms = 0.0, mu = 0.0;    // N/m, kg, kg
    double g = 9.81;                        // m/s^2
    std::string source;                     // where kt, ms and mu came from, in words
    std::string warning;                    // non-empty when a fallback was taken (and why)
    // N, (ms + mu) g, the static tyre load of Eq. (A.2); 1 when that is not a positive number.
    double load() const noexcept;
};

// The sim backend's plant is the scenario's (the truth the run saw); on the bench the
// config's design model gives the sprung mass and the rattle space is the supervisor's;
// kt and mu are in no daemon config, so Table 1's. `backend`: the one that ran (empty:
// cfg.backend). `config_loaded` false: cfg is the defaults standing in for a config that
// did not load (never the scenario's plant then). A non-positive xR becomes 0.04 m.
// Never throws for a scenario that does not load: the fallback is taken and `warning` says so.
MetricPlant metric_plant(const DaemonConfig& cfg, const std::string& backend, bool config_loaded = true);

}  // namespace suspd::config
