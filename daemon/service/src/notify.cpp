// The systemd notification protocol (sd_notify(3)) and the watchdog ping policy.
// The protocol is one datagram to $NOTIFY_SOCKET; speaking it directly rather than
// through libsystemd keeps six libraries (libgcrypt, liblzma, libzstd, liblz4, libcap,
// libgpg-error) out of a process whose every page mlockall() pins.
#include "suspd/service/notify.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <string>

namespace suspd::daemon {

namespace {

// sd_notify assignments are newline-separated: a newline inside the text would start a new one.
std::string one_line(std::string_view text) {
    std::string s(text);
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ' ';
    return s;
}

// Returns > 0 when sent, 0 when not under systemd (no $NOTIFY_SOCKET), -errno on failure.
int send(const std::string& state) {
    const char* path = std::getenv("NOTIFY_SOCKET");
    if (path == nullptr || *path == '\0') return 0;
    const std::size_t len = std::strlen(path);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    if ((path[0] != '/' && path[0] != '@') || len >= sizeof addr.sun_path) return -EINVAL;
    std::memcpy(addr.sun_path, path, len);
    if (path[0] == '@') addr.sun_path[0] = '\0';  // abstract namespace
    const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd < 0) return -errno;
    const auto alen = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + len);
    const ssize_t n = ::sendto(fd, state.data(), state.size(), MSG_NOSIGNAL, reinterpret_cast<sockaddr*>(&addr), alen);
    const int err = errno;
    ::close(fd);
    return n < 0 ? -err : 1;
}

}  // namespace

int notify_ready() { return send("READY=1"); }
int notify_status(std::string_view text) { return send("STATUS=" + one_line(text)); }
int notify_stopping() { return send("STOPPING=1"); }
int notify_watchdog() { return send("WATCHDOG=1"); }
int notify_ready_status(std::string_view text) { return send("READY=1\nSTATUS=" + one_line(text)); }

std::int64_t watchdog_ping_interval_ns() {
    // As sd_watchdog_enabled(3): WATCHDOG_USEC, and WATCHDOG_PID (when set) must be us.
    const char* u = std::getenv("WATCHDOG_USEC");
    if (u == nullptr) return 0;
    char* end = nullptr;
    const unsigned long long usec = std::strtoull(u, &end, 10);
    if (end == u || *end != '\0' || usec == 0) return 0;
    if (const char* pid = std::getenv("WATCHDOG_PID"); pid != nullptr && *pid != '\0') {
        if (std::strtoll(pid, nullptr, 10) != static_cast<long long>(::getpid())) return 0;
    }
    // sd_watchdog_enabled(3): "ping at half the interval" leaves a full half as margin.
    return static_cast<std::int64_t>(usec) * 1000 / 2;
}

WatchdogPinger::WatchdogPinger(std::int64_t interval_ns, std::uint64_t tick0, std::int64_t t0_ns) noexcept
    : interval_ns_(interval_ns), last_tick_(tick0), last_ping_ns_(t0_ns) {}

bool WatchdogPinger::should_ping(std::uint64_t tick_now, std::int64_t now_ns) noexcept {
    if (interval_ns_ <= 0 || now_ns - last_ping_ns_ < interval_ns_) return false;
    if (tick_now == last_tick_) {
        ++withheld_;  // alive by the clock, stuck by the counter: let systemd's timer run out
        return false;
    }
    last_tick_ = tick_now;
    last_ping_ns_ = now_ns;
    ++pings_;
    return true;
}

}  // namespace suspd::daemon
