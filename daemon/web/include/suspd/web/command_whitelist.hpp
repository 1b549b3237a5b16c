// What the page may ask of the daemon (POST /api/command): a control-protocol request object
// whose "cmd" is on the web's list, to which the web adds who asked ("via"). The daemon
// validates the rest of the request itself (one judge for suspctl and the page).
//
// Not on the list: status and subscribe (the web serves those itself), gains_load (a path
// on the daemon's machine, chosen by whoever reaches the page).
#pragma once
#include <span>
#include <string>
#include <string_view>

namespace suspd::web {

// arm, disarm, reset, controller, gains_set, record_start, record_stop, experiment_start,
// experiment_stop.
std::span<const char* const> web_commands() noexcept;

struct WebCommand {
    bool ok = false;
    std::string error;  // !ok: why (for the 400 reply)
    std::string line;   // ok: the request line to send, '\n'-terminated, "via" included
};

// Judges a POST body. Refused: not a JSON object, no string "cmd", a cmd not on the list, a
// "via" sent by the client. `via` is what the web adds ("web 127.0.0.1:51234"). Never throws
// (short of std::bad_alloc).
WebCommand web_command(std::string_view body, const std::string& via);

// "web 127.0.0.1:51234", "web [::1]:51234": the peer as the daemon's events name it.
std::string web_via(const std::string& peer_addr, int peer_port);

}  // namespace suspd::web
