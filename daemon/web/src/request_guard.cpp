#include "suspd/web/request_guard.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace suspd::web {

namespace {

// "192.168.1.5" or "[fe80::1]": an address, not a name.
bool is_ip_literal(std::string_view h) { return h != "localhost" && config::parse_web_listen(std::string(h) + ":1").has_value(); }

std::string port_suffix(const config::WebListen& l) { return ":" + std::to_string(l.port); }

}  // namespace

bool host_allowed(std::string_view host, const config::WebListen& listen) {
    const std::string suffix = port_suffix(listen);
    if (host.size() <= suffix.size() || host.substr(host.size() - suffix.size()) != suffix) return false;
    const std::string_view name = host.substr(0, host.size() - suffix.size());
    if (name == listen.url_host()) return true;
    if (listen.loopback) return name == "localhost" || name == "127.0.0.1" || name == "[::1]";
    // A wildcard listen: any address literal of this machine, never a name.
    if (listen.wildcard) return is_ip_literal(name);
    return false;
}

bool same_secret(std::string_view a, std::string_view b) noexcept {
    // Walk the longer string whole so the time says nothing about the first difference.
    const std::size_t n = a.size() > b.size() ? a.size() : b.size();
    unsigned char diff = a.size() == b.size() ? 0 : 1;
    for (std::size_t i = 0; i < n; ++i) {
        const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
        const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
        diff = static_cast<unsigned char>(diff | (x ^ y));
    }
    return diff == 0;
}

Verdict check_request(const RequestFacts& r, const config::WebListen& listen, const std::string& token) {
    if (!r.host || !host_allowed(*r.host, listen))
        return {403, "the Host header does not name this server (" + listen.url_host() + port_suffix(listen) + ")"};
    if (r.method != "GET" && r.method != "HEAD") {
        if (!r.x_suspd_request || *r.x_suspd_request != "1") return {403, "a request that changes something needs the header X-Suspd-Request: 1"};
        if (r.origin && *r.origin != "http://" + *r.host) return {403, "cross-origin request refused (Origin " + *r.origin + ")"};
    }
    const bool page_file = (r.method == "GET" || r.method == "HEAD") && r.path.rfind("/api/", 0) != 0;
    if (!token.empty() && !page_file) {
        bool ok = false;
        if (r.authorization && r.authorization->rfind("Bearer ", 0) == 0)
            ok = same_secret(std::string_view(*r.authorization).substr(7), token);
        if (!ok && r.token_param) ok = same_secret(*r.token_param, token);
        if (!ok) return {401, "this page needs its token: open it as /?token=..."};
    }
    return {};
}

std::string read_token_file(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
    if (fd < 0) throw std::runtime_error("web.token_file " + path + ": " + std::strerror(errno));
    struct stat st{};
    std::string text;
    std::string problem;
    if (::fstat(fd, &st) != 0) {
        problem = std::strerror(errno);
    } else if (!S_ISREG(st.st_mode)) {
        problem = "not a regular file";
    } else if ((st.st_mode & 077) != 0) {
        problem = "readable by others than its owner: chmod 600 " + path;
    } else if (st.st_size > 4096) {
        problem = "longer than 4096 bytes: that is not a token";
    } else {
        char buf[4097];
        ssize_t n = 0;
        std::size_t got = 0;
        while ((n = ::read(fd, buf + got, sizeof(buf) - got)) > 0) got += static_cast<std::size_t>(n);
        if (n < 0) problem = std::strerror(errno);
        text.assign(buf, got);
    }
    ::close(fd);
    if (!problem.empty()) throw std::runtime_error("web.token_file " + path + ": " + problem);
    const char* ws = " \t\r\n";
    const auto b = text.find_first_not_of(ws);
    text = b == std::string::npos ? std::string() : text.substr(b, text.find_last_not_of(ws) - b + 1);
    if (text.empty()) throw std::runtime_error("web.token_file " + path + " is empty");
    if (text.size() < 16)
        throw std::runtime_error("web.token_file " + path + ": the token is " + std::to_string(text.size()) +
                                 " characters, at least 16 are needed (e.g. 32 random hex digits)");
    for (const char c : text)
        if (static_cast<unsigned char>(c) < 0x21 || c == 0x7f)
            throw std::runtime_error("web.token_file " + path + ": the token holds white space or control characters");
    return text;
}

}  // namespace suspd::web
