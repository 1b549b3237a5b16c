// The client end of the control socket (see control_client.hpp).
#include "suspd/protocol/control_client.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <system_error>

#include "suspd/protocol/socket_util.hpp"

namespace suspd::daemon {
ControlClient::ControlClient(const std::string& path, std::chrono::milliseconds timeout)
    : path_(path), timeout_(timeout) {
    sockaddr_un addr;
    if (!fill_unix_address(path_, addr))
        throw ControlClientError("control socket path \"" + path_ + "\" is empty or too long");
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw ControlClientError("socket: " + errno_text(errno));
    // A blocking connect on a Unix socket waits only when the listener's backlog is full;
    // SO_SNDTIMEO bounds that wait (Linux applies it to connect on AF_UNIX).
    const auto us = std::chrono::duration_cast<std::chrono::microseconds>(timeout_).count();
    timeval tv{};
    tv.tv_sec = static_cast<time_t>(us / 1000000);
    tv.tv_usec = static_cast<suseconds_t>(us % 1000000);
    ::setsockopt(fd_, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof(tv));
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
        const int e = errno;
        close_fd(fd_);
        const char* hint = (e == EACCES || e == EPERM) ? " (is your user in the socket's group?)"
                                                       : " (suspd may not be running)";
        throw ControlClientError("cannot connect to " + path_ + ": " + errno_text(e) + hint);
    }
}

ControlClient::~ControlClient() { close_fd(fd_); }

void ControlClient::wait(short events, Clock::time_point deadline, const char* what) {
    for (;;) {
        const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now()).count();
        if (left <= 0)
            throw ControlClientError(std::string("no ") + what + " from " + path_ + " within " +
                                     std::to_string(timeout_.count()) + " ms (suspd may be busy or stuck)");
        pollfd p{fd_, events, 0};
        const int rc = ::poll(&p, 1, static_cast<int>(std::min<std::int64_t>(left, 60000)));
        if (rc > 0) return;
        if (rc < 0 && errno != EINTR) throw ControlClientError("poll on " + path_ + ": " + errno_text(errno));
    }
}

std::string ControlClient::request(std::string_view line) {
    std::string out(line);
    if (out.empty() || out.back() != '\n') out.push_back('\n');
    const auto deadline = Clock::now() + timeout_;
    if (fd_ < 0) throw ControlClientError("not connected to " + path_);
    for (std::size_t sent = 0; sent < out.size();) {
        wait(POLLOUT, deadline, "reply");
        const ssize_t n = ::send(fd_, out.data() + sent, out.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
        if (n < 0) {
            if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) continue;
            throw ControlClientError("sending to " + path_ + ": " + errno_text(errno));
        }
        sent += static_cast<std::size_t>(n);
    }
    return next_line(deadline, "reply");
}

std::string ControlClient::read_line() {
    if (fd_ < 0) throw ControlClientError("not connected to " + path_);
    return next_line(Clock::now() + timeout_, "line");
}

std::string ControlClient::next_line(Clock::time_point deadline, const char* what) {
    constexpr std::size_t kMaxReply = 16u << 20;  // a reply this big is not a reply
    for (;;) {
        if (const std::size_t nl = pending_.find('\n'); nl != std::string::npos) {
            std::string reply = pending_.substr(0, nl);
            pending_.erase(0, nl + 1);
            return reply;
        }
        if (pending_.size() > kMaxReply) throw ControlClientError(std::string(what) + " from " + path_ + " is too long");
        wait(POLLIN, deadline, what);
        char buf[4096];
        const ssize_t n = ::recv(fd_, buf, sizeof(buf), MSG_DONTWAIT);
        if (n == 0)
            throw ControlClientError(path_ + (std::string_view(what) == "reply" ? " closed the connection before replying"
                                                                                : " closed the connection"));
        if (n < 0) {
            if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) continue;
            throw ControlClientError("reading from " + path_ + ": " + errno_text(errno));
        }
        pending_.append(buf, static_cast<std::size_t>(n));
    }
}

}  // namespace suspd::daemon
