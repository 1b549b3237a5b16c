// Shared by the web tests: read an event stream for a while, a raw HTTP request.
#pragma once
#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <string>

namespace suspd::test {

// GET /api/events (plus `query`) until `done(text so far)` is true or `limit` passes; the text.
inline std::string read_events(int port, const std::function<bool(const std::string&)>& done,
                               std::chrono::milliseconds limit, const std::string& query = "",
                               int* status = nullptr) {
    httplib::Client cli("127.0.0.1", port);
    cli.set_read_timeout(std::chrono::seconds(5));
    std::string text;
    const auto deadline = std::chrono::steady_clock::now() + limit;
    auto res = cli.Get(("/api/events" + query).c_str(), [&](const char* data, std::size_t len) {
        text.append(data, len);
        return !done(text) && std::chrono::steady_clock::now() < deadline;
    });
    if (status) *status = res ? res->status : -1;
    return text;
}

inline std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
    return n;
}

// A TCP connection to 127.0.0.1:port with a small receive buffer, for a page that never reads.
inline int raw_connect(int port) {
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    int small = 4096;
    ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof(small));
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0) {
        ::close(fd);
        return -1;
    }
    return fd;
}

}  // namespace suspd::test
