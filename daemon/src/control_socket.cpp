// The control socket's server thread and its client end (see control_socket.hpp).
#include "suspd/daemon/control_socket.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <filesystem>
#include <grp.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <system_error>
#include <unistd.h>
#include <utility>
#include <vector>

#include "suspd/daemon/control_protocol.hpp"

namespace suspd::daemon {
namespace {

using Clock = std::chrono::steady_clock;

std::string errno_text(int e) { return std::error_code(e, std::system_category()).message(); }

[[noreturn]] void fail(const std::string& what, int e) { throw std::runtime_error(what + ": " + errno_text(e)); }

void close_fd(int& fd) noexcept {
    if (fd >= 0) ::close(fd);
    fd = -1;
}

// sun_path holds the path and its NUL; false if it does not fit.
bool fill_address(const std::string& path, sockaddr_un& addr) noexcept {
    addr = {};
    addr.sun_family = AF_UNIX;
    if (path.empty() || path.size() >= sizeof(addr.sun_path)) return false;
    std::copy(path.begin(), path.end(), addr.sun_path);
    return true;
}

// True if some process accepts connections on the socket file at `path`.
bool socket_is_live(const std::string& path) {
    sockaddr_un addr;
    if (!fill_address(path, addr)) return false;
    const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    if (fd < 0) return false;
    const int rc = ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr));
    const int e = errno;
    ::close(fd);
    // EAGAIN: a listener whose backlog is full is still a listener.
    return rc == 0 || e == EAGAIN || e == EINPROGRESS;
}

gid_t group_id(const std::string& name, const std::string& path) {
    long hint = ::sysconf(_SC_GETGR_R_SIZE_MAX);
    std::vector<char> buf(hint > 0 ? static_cast<std::size_t>(hint) : 16384);
    group gr{};
    group* found = nullptr;
    int rc = 0;
    while ((rc = ::getgrnam_r(name.c_str(), &gr, buf.data(), buf.size(), &found)) == ERANGE) buf.resize(buf.size() * 2);
    if (rc != 0) fail("control socket " + path + ": cannot look up group \"" + name + "\"", rc);
    if (found == nullptr) throw std::runtime_error("control socket " + path + ": no such group \"" + name + "\"");
    return gr.gr_gid;
}

// One connected client of the server.
struct Client {
    int fd = -1;
    std::string in;   // received bytes not yet consumed (at most one partial line past the complete ones)
    std::string out;  // reply bytes not yet sent
    std::size_t out_sent = 0;
    bool close_after_flush = false;  // oversize line: say so, then hang up
    bool dead = false;
    Clock::time_point last_activity{};
};

// Best-effort one-shot reply to a socket we are about to close (never waits).
void send_and_forget(int fd, const std::string& bytes) noexcept {
    [[maybe_unused]] const ssize_t n = ::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
}

}  // namespace

// ---------------------------------------------------------------- server

ControlSocket::ControlSocket(std::string path, LoopControl& loop, std::string group, ControlSocketLimits limits)
    : path_(std::move(path)), loop_(loop), group_(std::move(group)), limits_(limits) {}

ControlSocket::~ControlSocket() { stop(); }

void ControlSocket::start() {
    if (running()) throw std::runtime_error("control socket " + path_ + ": already started");
    // The socket is bound under a temporary name, given its mode and group, then renamed
    // onto `path`: it never appears there with looser permissions, and a stale socket file
    // is replaced atomically.
    const std::string tmp = path_ + ".new";
    sockaddr_un addr;
    if (path_.empty() || !fill_address(tmp, addr))
        throw std::runtime_error("control socket path \"" + path_ + "\" is empty or too long (at most " +
                                 std::to_string(sizeof(addr.sun_path) - 1 - 4) + " bytes)");

    const std::filesystem::path parent = std::filesystem::path(path_).parent_path();
    if (!parent.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(parent, ec);
        if (ec) throw std::runtime_error("control socket " + path_ + ": cannot create directory " + parent.string() +
                                         ": " + ec.message());
    }
    for (const std::string& p : {path_, tmp}) {
        struct stat st {};
        if (::lstat(p.c_str(), &st) != 0) {
            if (errno != ENOENT) fail("control socket " + path_ + ": cannot stat " + p, errno);
            continue;
        }
        if (!S_ISSOCK(st.st_mode))
            throw std::runtime_error("control socket " + path_ + ": refusing to replace " + p +
                                     ", which exists and is not a socket");
        if (socket_is_live(p))
            throw std::runtime_error("control socket " + path_ + " is in use by another process (is suspd already running?)");
    }
    if (::unlink(tmp.c_str()) != 0 && errno != ENOENT) fail("control socket " + path_ + ": cannot remove stale " + tmp, errno);

    const gid_t gid = group_.empty() ? static_cast<gid_t>(-1) : group_id(group_, path_);
    try {
        wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
        if (wake_fd_ < 0) fail("control socket " + path_ + ": eventfd", errno);
        listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
        if (listen_fd_ < 0) fail("control socket " + path_ + ": socket", errno);
        if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0)
            fail("control socket " + path_ + ": cannot bind " + tmp, errno);
        if (::chmod(tmp.c_str(), 0660) != 0) fail("control socket " + path_ + ": cannot chmod 0660", errno);
        if (!group_.empty() && ::chown(tmp.c_str(), static_cast<uid_t>(-1), gid) != 0)
            fail("control socket " + path_ + ": cannot chown to group \"" + group_ + "\"", errno);
        if (::listen(listen_fd_, 16) != 0) fail("control socket " + path_ + ": listen", errno);
        if (::rename(tmp.c_str(), path_.c_str()) != 0) fail("control socket " + path_ + ": cannot rename " + tmp, errno);
        struct stat st {};
        if (::lstat(path_.c_str(), &st) != 0) fail("control socket " + path_ + ": cannot stat", errno);
        dev_ = st.st_dev;
        ino_ = st.st_ino;
        thread_ = std::thread([this] { serve(); });
    } catch (...) {
        ::unlink(tmp.c_str());
        if (ino_ != 0) ::unlink(path_.c_str());
        ino_ = 0;
        close_fd(listen_fd_);
        close_fd(wake_fd_);
        throw;
    }
}

void ControlSocket::stop() noexcept {
    if (thread_.joinable()) {
        const std::uint64_t one = 1;
        [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof(one));
        thread_.join();
    }
    close_fd(listen_fd_);
    close_fd(wake_fd_);
    // Remove the file only if it is still the socket we created (a successor may own `path`).
    struct stat st {};
    if (ino_ != 0 && ::lstat(path_.c_str(), &st) == 0 && st.st_dev == dev_ && st.st_ino == ino_) ::unlink(path_.c_str());
    ino_ = 0;
}

void ControlSocket::serve() noexcept {
    std::vector<Client> clients;
    std::vector<pollfd> fds;
    const std::string too_many =
        encode_reply(Reply{false, "too many control clients (" + std::to_string(limits_.max_clients) + "); try again", nullptr});

    // Turns complete lines into replies, one at a time: the next line waits until the
    // previous reply has gone, so a client that pipelines without reading is throttled.
    auto advance = [&](Client& c) {
        while (c.out.empty() && !c.close_after_flush) {
            const std::size_t nl = c.in.find('\n');
            if (nl == std::string::npos ? c.in.size() > limits_.max_line : nl > limits_.max_line) {
                c.out = encode_reply(Reply{false,
                                           "request line longer than " + std::to_string(limits_.max_line) +
                                               " bytes; closing the connection",
                                           nullptr});
                c.out_sent = 0;
                c.close_after_flush = true;
                c.in.clear();
                return;
            }
            if (nl == std::string::npos) return;
            const std::string line = c.in.substr(0, nl);
            c.in.erase(0, nl + 1);
            c.out = encode_reply(dispatch(loop_, line));
            c.out_sent = 0;
        }
    };
    auto flush = [&](Client& c) {
        while (c.out_sent < c.out.size()) {
            const ssize_t n = ::send(c.fd, c.out.data() + c.out_sent, c.out.size() - c.out_sent, MSG_NOSIGNAL | MSG_DONTWAIT);
            if (n < 0) {
                if (errno == EAGAIN || errno == EWOULDBLOCK) return;
                if (errno == EINTR) continue;
                c.dead = true;
                return;
            }
            c.out_sent += static_cast<std::size_t>(n);
            c.last_activity = Clock::now();
        }
        c.out.clear();
        c.out_sent = 0;
        if (c.close_after_flush) {
            c.dead = true;
            return;
        }
        advance(c);
    };
    auto receive = [&](Client& c) {
        char buf[4096];
        const ssize_t n = ::recv(c.fd, buf, sizeof(buf), MSG_DONTWAIT);
        if (n == 0) {
            c.dead = true;  // hung up; a partial line dies with it
            return;
        }
        if (n < 0) {
            if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) c.dead = true;
            return;
        }
        c.in.append(buf, static_cast<std::size_t>(n));
        c.last_activity = Clock::now();
        advance(c);
    };
    auto accept_all = [&] {
        for (;;) {
            const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
            if (fd < 0) {
                // EAGAIN: drained. EMFILE and friends: leave the rest in the backlog for now.
                if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR && errno != ECONNABORTED)
                    spdlog::warn("control socket {}: accept: {}", path_, errno_text(errno));
                if (errno == EINTR || errno == ECONNABORTED) continue;
                return;
            }
            if (clients.size() >= limits_.max_clients) {
                send_and_forget(fd, too_many);
                ::close(fd);
                continue;
            }
            Client c;
            c.fd = fd;
            c.last_activity = Clock::now();
            clients.push_back(std::move(c));
        }
    };

    for (;;) {
        try {
            const auto now = Clock::now();
            int timeout_ms = -1;
            fds.clear();
            fds.push_back({wake_fd_, POLLIN, 0});
            fds.push_back({listen_fd_, POLLIN, 0});
            for (const Client& c : clients) {
                const bool writing = !c.out.empty();
                fds.push_back({c.fd, static_cast<short>(writing ? POLLOUT : POLLIN), 0});
                const auto left = std::chrono::ceil<std::chrono::milliseconds>(c.last_activity + limits_.client_timeout - now);
                const int ms = static_cast<int>(std::clamp<std::int64_t>(left.count(), 0, 60000));
                timeout_ms = timeout_ms < 0 ? ms : std::min(timeout_ms, ms);
            }
            if (::poll(fds.data(), fds.size(), timeout_ms) < 0) {
                if (errno == EINTR) continue;
                spdlog::error("control socket {}: poll: {}; retrying", path_, errno_text(errno));
                ::usleep(100000);  // ENOMEM and the like: do not spin
                continue;
            }
            if (fds[0].revents != 0) break;  // stop()
            for (std::size_t i = 0; i < clients.size(); ++i) {
                Client& c = clients[i];
                const short rev = fds[i + 2].revents;
                if (rev & POLLOUT) flush(c);
                else if (rev & (POLLIN | POLLHUP | POLLERR)) receive(c);
                if (!c.dead && !c.out.empty()) flush(c);  // most replies fit the socket buffer at once
                if (!c.dead && Clock::now() - c.last_activity >= limits_.client_timeout) {
                    if (!c.in.empty() && c.out.empty())
                        send_and_forget(c.fd, encode_reply(Reply{false,
                                                                 "timed out waiting for the end of the request line; "
                                                                 "closing the connection",
                                                                 nullptr}));
                    c.dead = true;
                }
            }
            for (Client& c : clients)
                if (c.dead) close_fd(c.fd);
            std::erase_if(clients, [](const Client& c) { return c.fd < 0; });
            if (fds[1].revents & POLLIN) accept_all();
        } catch (const std::exception& e) {
            // Only allocation can get here; shed the clients rather than end the server.
            spdlog::error("control socket {}: {}; dropping {} client(s)", path_, e.what(), clients.size());
            for (Client& c : clients) close_fd(c.fd);
            clients.clear();
        }
    }
    for (Client& c : clients) close_fd(c.fd);
}

// ---------------------------------------------------------------- client

ControlClient::ControlClient(const std::string& path, std::chrono::milliseconds timeout)
    : path_(path), timeout_(timeout) {
    sockaddr_un addr;
    if (!fill_address(path_, addr))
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

std::string ControlClient::request(std::string_view line) {
    constexpr std::size_t kMaxReply = 16u << 20;  // a reply this big is not a reply
    std::string out(line);
    if (out.empty() || out.back() != '\n') out.push_back('\n');
    const auto deadline = Clock::now() + timeout_;
    auto wait = [&](short events) {
        for (;;) {
            const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now()).count();
            if (left <= 0)
                throw ControlClientError("no reply from " + path_ + " within " + std::to_string(timeout_.count()) +
                                         " ms (suspd may be busy or stuck)");
            pollfd p{fd_, events, 0};
            const int rc = ::poll(&p, 1, static_cast<int>(std::min<std::int64_t>(left, 60000)));
            if (rc > 0) return;
            if (rc < 0 && errno != EINTR) throw ControlClientError("poll on " + path_ + ": " + errno_text(errno));
        }
    };
    if (fd_ < 0) throw ControlClientError("not connected to " + path_);
    for (std::size_t sent = 0; sent < out.size();) {
        wait(POLLOUT);
        const ssize_t n = ::send(fd_, out.data() + sent, out.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
        if (n < 0) {
            if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) continue;
            throw ControlClientError("sending to " + path_ + ": " + errno_text(errno));
        }
        sent += static_cast<std::size_t>(n);
    }
    for (;;) {
        if (const std::size_t nl = pending_.find('\n'); nl != std::string::npos) {
            std::string reply = pending_.substr(0, nl);
            pending_.erase(0, nl + 1);
            return reply;
        }
        if (pending_.size() > kMaxReply) throw ControlClientError("reply from " + path_ + " is too long");
        wait(POLLIN);
        char buf[4096];
        const ssize_t n = ::recv(fd_, buf, sizeof(buf), MSG_DONTWAIT);
        if (n == 0) throw ControlClientError(path_ + " closed the connection before replying");
        if (n < 0) {
            if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) continue;
            throw ControlClientError("reading from " + path_ + ": " + errno_text(errno));
        }
        pending_.append(buf, static_cast<std::size_t>(n));
    }
}

}  // namespace suspd::daemon
