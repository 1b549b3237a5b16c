#include "suspd/config/web_listen.hpp"

#include <arpa/inet.h>

#include <charconv>
#include <cstdint>

namespace suspd::config {

namespace {

bool fail(std::string* why, const std::string& text) {
    if (why) *why = text;
    return false;
}

// Four decimal fields 0..255, no leading zeros (which some parsers read as octal), nothing else.
bool parse_ipv4(std::string_view s, std::uint8_t out[4]) {
    int field = 0;
    std::size_t i = 0;
    while (field < 4) {
        const std::size_t start = i;
        unsigned v = 0;
        while (i < s.size() && s[i] >= '0' && s[i] <= '9' && i - start < 3) v = v * 10 + unsigned(s[i++] - '0');
        const std::size_t len = i - start;
        if (len == 0 || v > 255 || (len > 1 && s[start] == '0')) return false;
        out[field++] = static_cast<std::uint8_t>(v);
        if (field < 4) {
            if (i >= s.size() || s[i] != '.') return false;
            ++i;
        }
    }
    return i == s.size();
}

}  // namespace

std::optional<WebListen> parse_web_listen(std::string_view text, std::string* why) {
    const std::string example = " (e.g. 127.0.0.1:8080, [::1]:8080 or localhost:8080)";
    const auto colon = text.rfind(':');
    if (colon == std::string_view::npos || colon == 0) {
        fail(why, "'" + std::string(text) + "' is not HOST:PORT" + example);
        return std::nullopt;
    }
    const std::string_view host = text.substr(0, colon), port = text.substr(colon + 1);
    int p = 0;
    const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), p);
    if (port.empty() || ec != std::errc() || end != port.data() + port.size() || p < 1 || p > 65535 ||
        (port.size() > 1 && port[0] == '0')) {
        fail(why, "port '" + std::string(port) + "' is not a number in [1, 65535]" + example);
        return std::nullopt;
    }
    WebListen w;
    w.port = p;
    if (host == "localhost") {
        w.host = "localhost";
        w.loopback = true;
        return w;
    }
    if (host.front() == '[') {
        if (host.size() < 3 || host.back() != ']') {
            fail(why, "'" + std::string(host) + "' is not a bracketed IPv6 address" + example);
            return std::nullopt;
        }
        const std::string inner(host.substr(1, host.size() - 2));
        in6_addr a{};
        // Hex digits, colons and dots only: no zone (%eth0), and no NUL hiding a tail from inet_pton.
        if (inner.find_first_not_of("0123456789abcdefABCDEF:.") != std::string::npos ||
            ::inet_pton(AF_INET6, inner.c_str(), &a) != 1) {
            fail(why, "'" + inner + "' is not an IPv6 address" + example);
            return std::nullopt;
        }
        w.host = inner;
        w.ipv6 = true;
        w.loopback = IN6_IS_ADDR_LOOPBACK(&a);
        w.wildcard = IN6_IS_ADDR_UNSPECIFIED(&a);
        return w;
    }
    std::uint8_t b[4];
    if (!parse_ipv4(host, b)) {
        fail(why, "host '" + std::string(host) + "' is not a dotted IPv4 address, a bracketed IPv6 address or localhost" +
                      example);
        return std::nullopt;
    }
    w.host = std::string(host);
    w.loopback = b[0] == 127;
    w.wildcard = b[0] == 0 && b[1] == 0 && b[2] == 0 && b[3] == 0;
    return w;
}

}  // namespace suspd::config
