// What `suspd run` checks before it takes the instance lock or touches the card: the
// supervisor on the card, the card's device node, the real-time priority ceiling and the
// control socket's group. Each refusal names the key (file:line) and the fix.
#pragma once
#include <string>

#include "suspd/config/daemon_config.hpp"
#include "suspd/realtime/rt_setup.hpp"

namespace suspd::daemon {

struct DaemonOptions;

// Runs the checks in that order; throws StartupError(kExitBadInput) at the first that
// fails. Returns the backend in force (--backend, else daq.backend). With
// --allow-degraded a priority above the ceiling is a loud warning instead.
std::string check_before_start(const config::DaemonConfig& cfg, const DaemonOptions& opt);

// True when `path` does not exist (ENOENT, ENOTDIR): no card, as opposed to a node that
// cannot be opened (permissions, no board attached), which comedi_open explains.
bool device_node_missing(const std::string& path) noexcept;
// `backend_flag`: --backend as given (empty: the config chose comedi).
std::string missing_card_message(const config::DaemonConfig& cfg, const std::string& backend_flag);
// Empty when `priority` fits under `c`; else the refusal, naming loop.priority's origin.
std::string priority_ceiling_problem(const config::DaemonConfig& cfg, const PriorityCeiling& c,
                                     const std::string& backend);
// Empty when this process may give the socket to socket.group (it exists, and the process
// is a member or holds CAP_CHOWN); else why not and what to do.
std::string socket_group_problem(const config::DaemonConfig& cfg);

}  // namespace suspd::daemon
