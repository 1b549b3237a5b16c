// `web.listen`: where `suspd web` serves the page, "HOST:PORT" with HOST a dotted IPv4
// address, a bracketed IPv6 address ("[::1]") or "localhost". Pure parsing: no resolving,
// no sockets, so the config loader and the web process judge the same text the same way.
#pragma once
#include <optional>
#include <string>
#include <string_view>

namespace suspd::config {

struct WebListen {
    std::string host;       // as written, without brackets: "127.0.0.1", "::1", "localhost"
    int port = 0;           // 1..65535
    bool ipv6 = false;      // the host was bracketed
    bool loopback = false;  // 127.0.0.0/8, ::1 or localhost: reachable from this machine only
    bool wildcard = false;  // 0.0.0.0 or [::]: every address of the machine
    // The host as a Host header or URL spells it: "127.0.0.1", "[::1]", "localhost".
    std::string url_host() const { return ipv6 ? "[" + host + "]" : host; }
};

// The parsed address, or nullopt with *why saying what is wrong (for the loader's message).
std::optional<WebListen> parse_web_listen(std::string_view text, std::string* why = nullptr);

}  // namespace suspd::config
