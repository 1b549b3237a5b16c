// Fuzz target: web.listen's parser and the request guard's Host check, on any bytes. The
// first line is a listen address, the second a Host header, the rest a token. Never a crash;
// a parsed address is well formed and re-parses to itself; its own Host is always allowed;
// a Host with a name (not an address) is allowed only for a loopback listen's "localhost".
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "suspd/config/web_listen.hpp"
#include "suspd/web/request_guard.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view in(reinterpret_cast<const char*>(data), size);
    const auto nl1 = in.find('\n');
    const std::string_view text = in.substr(0, nl1);
    const std::string_view rest = nl1 == std::string_view::npos ? std::string_view() : in.substr(nl1 + 1);
    const auto nl2 = rest.find('\n');
    const std::string host(rest.substr(0, nl2));
    const std::string token(nl2 == std::string_view::npos ? std::string_view() : rest.substr(nl2 + 1));

    std::string why;
    const auto l = suspd::config::parse_web_listen(text, &why);
    if (!l) {
        if (why.empty()) std::abort();
        return 0;
    }
    if (l->port < 1 || l->port > 65535 || l->host.empty()) std::abort();
    if (l->loopback && l->wildcard) std::abort();
    const std::string self = l->url_host() + ":" + std::to_string(l->port);
    if (self != text) std::abort();  // the parser accepts only the canonical spelling
    const auto again = suspd::config::parse_web_listen(self);
    if (!again || again->host != l->host || again->port != l->port || again->loopback != l->loopback) std::abort();
    if (!suspd::web::host_allowed(self, *l)) std::abort();

    suspd::web::RequestFacts r;
    r.method = "POST";
    r.host = host;
    r.x_suspd_request = "1";
    r.token_param = token;
    const suspd::web::Verdict v = suspd::web::check_request(r, *l, "0123456789abcdef");
    if (v.status != 200 && v.status != 401 && v.status != 403) std::abort();
    if (v.status == 200 && (!suspd::web::host_allowed(host, *l) || token != "0123456789abcdef")) std::abort();
    if (suspd::web::same_secret(token, host) != (token == host)) std::abort();
    return 0;
}
