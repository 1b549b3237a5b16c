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

// Who asked: "uid 1000 pid 4242" (the socket's SO_PEERCRED), "SIGHUP from pid 1", ...
// Recorded with every change the request makes.
struct Origin {
    std::string who = "local";
};

class CommandHandler {
public:
    virtual ~CommandHandler() = default;
    // {"state":…, "tick":…, "controller":…, "gains":{…}, "latency_us":{…}, "compute_us":{…},
    //  "overruns":…, "drops":…, "last_fault":{…}, "recording":…}
    virtual Reply status() = 0;
    virtual Reply arm(const Origin& from) = 0;
    virtual Reply disarm(const Origin& from) = 0;
    virtual Reply reset(const Origin& from) = 0;
    virtual Reply controller(const std::string& name, const Origin& from) = 0;  // passive | smc | smc-ndob (IDLE only)
    // key=value pairs with the gains file's keys (lambda, eta, v1, v2, switching, phi, ...);
    // validated exactly like the config; on success data = {"tick": <tick it took effect>}.
    virtual Reply gains_set(const std::map<std::string, std::string>& kv, const Origin& from) = 0;
    virtual Reply gains_load(const std::string& file, const Origin& from) = 0;
    virtual Reply record_start(const std::string& file, const Origin& from) = 0;
    virtual Reply record_stop(const Origin& from) = 0;
    // An experiment file (config/experiments/NAME, or a path the daemon can read), run in the
    // loop; on success data = {"name", "file", "recording", "tick", ...}. Stop: the road ramps
    // home and the experiment ends "stopped". Handlers without experiments refuse both.
    virtual Reply experiment_start(const std::string& /*file*/, const Origin& /*from*/) {
        return {false, "experiments are not supported here", nullptr};
    }
    virtual Reply experiment_stop(const Origin& /*from*/) { return {false, "experiments are not supported here", nullptr}; }
};

}  // namespace suspd::daemon
