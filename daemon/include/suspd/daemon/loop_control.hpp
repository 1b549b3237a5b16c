// What the control socket (and SIGHUP) may ask of the running daemon. Implemented by
// the `run` command; every call is made from a non-real-time thread, returns promptly
// and never blocks the loop (requests reach the loop through a lock-free mailbox).
#pragma once
#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace suspd::daemon {

struct Reply {
    bool ok = true;
    std::string error;            // why it was refused, when !ok
    nlohmann::json data = nullptr;  // payload (status object, applied tick, ...)
};

class LoopControl {
public:
    virtual ~LoopControl() = default;
    // {"state":…, "tick":…, "controller":…, "gains":{…}, "latency_us":{…}, "compute_us":{…},
    //  "overruns":…, "drops":…, "last_fault":{…}, "recording":…}
    virtual Reply status() = 0;
    virtual Reply arm() = 0;
    virtual Reply disarm() = 0;
    virtual Reply reset() = 0;
    virtual Reply controller(const std::string& name) = 0;        // passive | smc | smc-ndob (IDLE only)
    // key=value pairs with the gains file's keys (lambda, eta, v1, v2, switching, phi, ...);
    // validated exactly like the config; on success data = {"tick": <tick it took effect>}.
    virtual Reply gains_set(const std::map<std::string, std::string>& kv) = 0;
    virtual Reply gains_load(const std::string& file) = 0;
    virtual Reply record_start(const std::string& file) = 0;
    virtual Reply record_stop() = 0;
};

}  // namespace suspd::daemon
