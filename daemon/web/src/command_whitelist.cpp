#include "suspd/web/command_whitelist.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "suspd/protocol/control_protocol.hpp"

namespace suspd::web {

namespace {
constexpr const char* kCommands[] = {"arm",          "disarm",      "reset",
                                     "controller",   "gains_set",   "record_start",
                                     "record_stop",  "experiment_start", "experiment_stop"};
}  // namespace

std::span<const char* const> web_commands() noexcept { return kCommands; }

WebCommand web_command(std::string_view body, const std::string& via) {
    using nlohmann::json;
    WebCommand out;
    if (body.size() > daemon::kMaxRequestBytes) {
        out.error = "the request is longer than " + std::to_string(daemon::kMaxRequestBytes) + " bytes";
        return out;
    }
    json j = json::parse(body.begin(), body.end(), nullptr, false);
    if (j.is_discarded()) {
        out.error = "the request is not valid JSON";
        return out;
    }
    if (!j.is_object()) {
        out.error = "the request must be a JSON object like {\"cmd\":\"arm\"}";
        return out;
    }
    const auto cmd = j.find("cmd");
    if (cmd == j.end() || !cmd->is_string()) {
        out.error = "the request has no string \"cmd\"";
        return out;
    }
    const std::string& name = cmd->get_ref<const std::string&>();
    if (std::none_of(std::begin(kCommands), std::end(kCommands), [&](const char* c) { return name == c; })) {
        std::string list;
        for (const char* c : kCommands) list += (list.empty() ? "" : ", ") + std::string(c);
        out.error = "\"" + name + "\" is not a command the web page may send (allowed: " + list + ")";
        return out;
    }
    if (j.contains("via")) {
        out.error = "\"via\" is set by the web server, not by the page";
        return out;
    }
    j["via"] = via;
    out.line = daemon::encode_request(j);
    out.ok = true;
    return out;
}

std::string web_via(const std::string& peer_addr, int peer_port) {
    const bool v6 = peer_addr.find(':') != std::string::npos;
    return "web " + (v6 ? "[" + peer_addr + "]" : peer_addr) + ":" + std::to_string(peer_port);
}

}  // namespace suspd::web
