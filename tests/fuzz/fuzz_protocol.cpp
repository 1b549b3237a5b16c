// Fuzz target: one request line of any bytes, as the control socket's server sees it.
// dispatch() must answer every line with a reply (never throw, never crash); the stub
// handler runs gains_set through the real override path, as the daemon's does, since a
// socket line reached it before (an empty key crashed the daemon; a self-alias overflowed).
// An experiment's file reaching the handler must have passed the protocol's path checks.
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "suspd/config/daemon_config.hpp"
#include "suspd/protocol/control_protocol.hpp"

namespace {

using suspd::daemon::Origin;
using suspd::daemon::Reply;

class StubHandler final : public suspd::daemon::CommandHandler {
public:
    Reply status() override { return {true, "", {{"state", "IDLE"}}}; }
    Reply arm(const Origin&) override { return {}; }
    Reply disarm(const Origin&) override { return {}; }
    Reply reset(const Origin&) override { return {}; }
    Reply controller(const std::string&, const Origin&) override { return {}; }
    Reply gains_set(const std::map<std::string, std::string>& kv, const Origin&) override {
        std::vector<suspd::config::Override> sets;
        for (const auto& [k, v] : kv) sets.push_back({k, v});
        try {
            suspd::config::apply_gain_overrides(suspd::control::Gains{}, sets);
        } catch (const suspd::config::ConfigError& e) {
            return {false, e.what(), nullptr};
        }
        return {};
    }
    Reply gains_load(const std::string&, const Origin&) override { return {}; }
    Reply record_start(const std::string&, const Origin&) override { return {}; }
    Reply record_stop(const Origin&) override { return {}; }
    // The daemon opens the file it is given: that loader has its own target
    // (fuzz_config_loader); here the request's checks (path(): no control characters, a
    // bounded length) are what a line reaches.
    Reply experiment_start(const std::string& file, const Origin&) override {
        if (file.empty() || file.size() > 4095) std::abort();
        for (const char c : file)
            if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) std::abort();
        return {true, "", {{"file", file}}};
    }
    Reply experiment_stop(const Origin&) override { return {}; }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static StubHandler handler;
    const std::string line(reinterpret_cast<const char*>(data), size);
    suspd_fuzz::expect_only_config_errors("dispatch", [&] {
        (void)suspd::daemon::request_lane(line);
        const Reply r = suspd::daemon::dispatch(handler, line, Origin{"fuzz"});
        const std::string out = suspd::daemon::encode_reply(r);
        if (out.empty() || out.back() != '\n') std::abort();
    });
    return 0;
}
