// Fuzz target: one request line of any bytes, as the control socket's server sees it.
// dispatch() must answer every line with a reply (never throw, never crash); the stub
// handler runs gains_set through the real override path, as the daemon's does, since a
// socket line reached it before (an empty key crashed the daemon; a self-alias overflowed).
// An experiment's file reaching the handler must have passed the protocol's path checks.
// A relay's "via" reaching the handler (in its Origin) must have passed its checks too:
// 1..200 bytes, no control characters, only on a state-changing request; subscribe never
// reaches the handler, and check_subscribe() answers every line.
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "suspd/config/daemon_config.hpp"
#include "suspd/protocol/control_protocol.hpp"

namespace {

using suspd::daemon::Origin;
using suspd::daemon::Reply;

// The origin the protocol hands on: the peer's ("fuzz"), or it plus " via " and a valid via.
void check_origin(const Origin& o) {
    if (o.who == "fuzz") return;
    const std::string head = "fuzz via ";
    if (o.who.compare(0, head.size(), head) != 0) std::abort();
    const std::string via = o.who.substr(head.size());
    if (via.empty() || via.size() > 200) std::abort();
    for (const char c : via)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) std::abort();
}

class StubHandler final : public suspd::daemon::CommandHandler {
public:
    Reply status() override { return {true, "", {{"state", "IDLE"}}}; }
    Reply arm(const Origin& o) override { return seen(o); }
    Reply disarm(const Origin& o) override { return seen(o); }
    Reply reset(const Origin& o) override { return seen(o); }
    Reply controller(const std::string&, const Origin& o) override { return seen(o); }
    Reply gains_set(const std::map<std::string, std::string>& kv, const Origin& o) override {
        check_origin(o);
        std::vector<suspd::config::Override> sets;
        for (const auto& [k, v] : kv) sets.push_back({k, v});
        try {
            suspd::config::apply_gain_overrides(suspd::control::Gains{}, sets);
        } catch (const suspd::config::ConfigError& e) {
            return {false, e.what(), nullptr};
        }
        return {};
    }
    Reply gains_load(const std::string&, const Origin& o) override { return seen(o); }
    Reply record_start(const std::string&, const Origin& o) override { return seen(o); }
    Reply record_stop(const Origin& o) override { return seen(o); }
    // The daemon opens the file it is given: that loader has its own target
    // (fuzz_config_loader); here the request's checks (path(): no control characters, a
    // bounded length) are what a line reaches.
    Reply experiment_start(const std::string& file, const Origin& o) override {
        check_origin(o);
        if (file.empty() || file.size() > 4095) std::abort();
        for (const char c : file)
            if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) std::abort();
        return {true, "", {{"file", file}}};
    }
    Reply experiment_stop(const Origin& o) override { return seen(o); }

private:
    static Reply seen(const Origin& o) {
        check_origin(o);
        return {};
    }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static StubHandler handler;
    const std::string line(reinterpret_cast<const char*>(data), size);
    suspd_fuzz::expect_only_config_errors("dispatch", [&] {
        const auto lane = suspd::daemon::request_lane(line);
        const Reply sub = suspd::daemon::check_subscribe(line);
        // Only a subscribe line may pass check_subscribe, and dispatch never streams one.
        if (sub.ok && lane != suspd::daemon::RequestLane::Subscribe) std::abort();
        const Reply r = suspd::daemon::dispatch(handler, line, Origin{"fuzz"});
        if (lane == suspd::daemon::RequestLane::Subscribe && r.ok) std::abort();
        const std::string out = suspd::daemon::encode_reply(r);
        if (out.empty() || out.back() != '\n') std::abort();
    });
    return 0;
}
