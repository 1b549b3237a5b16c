// The checks every HTTP request to `suspd web` passes before it reaches a handler. Pure
// functions of the request's headers, so each refusal is tested without a socket.
//
// - Host must name the listen address (DNS rebinding: a page on evil.example whose name
//   later resolves to 127.0.0.1 sends Host: evil.example). A loopback listen also takes
//   localhost, 127.0.0.1 and [::1] with its port; a wildcard listen (0.0.0.0, [::]) any
//   IP-literal host with its port (a rebinding attack always carries a name), and it has a
//   token anyway (the loader insists).
// - A POST needs X-Suspd-Request: 1 (a cross-site form cannot set it without a CORS
//   preflight, which we never grant) and, when the browser sends Origin, Origin must be
//   "http://" + Host (CSRF).
// - With a token, every request under /api/ (what shows or changes the bench) carries it as
//   "Authorization: Bearer T" or ?token=T (EventSource cannot set headers), compared in
//   constant time. The page's own files (/, /app.js, /app.css, /vendor/...) are the same for
//   everyone and hold nothing of the bench: a browser fetches them without the token (it adds
//   neither header nor query to <script src>), so they pass without it.
#pragma once
#include <optional>
#include <string>
#include <string_view>

#include "suspd/config/web_listen.hpp"

namespace suspd::web {

struct RequestFacts {
    std::string method;                 // "GET", "POST", ...
    std::string path;                   // "/api/events", without the query
    std::optional<std::string> host;    // the Host header
    std::optional<std::string> origin;  // the Origin header
    std::optional<std::string> x_suspd_request;
    std::optional<std::string> authorization;
    std::optional<std::string> token_param;  // ?token=
};

struct Verdict {
    int status = 200;   // 200: let it through; else 401 or 403
    std::string error;  // why, for the JSON body and the log
};

// `listen` with its actual port (it may differ from the config's when that was 0).
// `token` empty: no token needed.
Verdict check_request(const RequestFacts& r, const config::WebListen& listen, const std::string& token);

// True when Host `host` names `listen` (see above).
bool host_allowed(std::string_view host, const config::WebListen& listen);

// Equal strings, in time that depends on the lengths only (not on where they differ).
bool same_secret(std::string_view a, std::string_view b) noexcept;

// The token of `web.token_file`: its contents with surrounding white space trimmed. Throws
// std::runtime_error naming the file when it cannot be read, is group/world accessible
// (mode & 077), is empty or shorter than 16 characters.
std::string read_token_file(const std::string& path);

}  // namespace suspd::web
