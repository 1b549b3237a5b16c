#include "socket_server.hpp"

#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

#include "suspd/protocol/control_protocol.hpp"
#include "suspd/protocol/socket_util.hpp"

namespace suspd::daemon::detail {

namespace {

// Best-effort one-shot reply to a socket we are about to close (never waits).
void send_and_forget(int fd, const std::string& bytes) noexcept {
    [[maybe_unused]] const ssize_t n = ::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
}

std::string refusal(const std::string& why) { return encode_reply(Reply{false, why, nullptr}); }

Origin peer_of(int fd) {
    ucred cred{};
    socklen_t len = sizeof cred;
    if (::getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) != 0) return {"an unknown peer"};
    return {"uid " + std::to_string(cred.uid) + " pid " + std::to_string(cred.pid)};
}

}  // namespace

SocketServer::SocketServer(int listen_fd, int wake_fd, const std::string& path, CommandHandler& handler,
                           const ControlSocketLimits& limits, TelemetryHub* hub)
    : listen_fd_(listen_fd),
      wake_fd_(wake_fd),
      path_(path),
      handler_(handler),
      limits_(limits),
      lanes_(handler),
      hub_(hub) {}

void SocketServer::run() noexcept {
    for (;;) {
        try {
            if (!poll_once()) break;
        } catch (const std::exception& e) {
            // Only allocation can get here; shed the clients rather than end the server.
            spdlog::error("control socket {}: {}; dropping {} client(s)", path_, e.what(), clients_.size());
            for (Client& c : clients_) close_fd(c.fd);
            clients_.clear();
        }
    }
    for (Client& c : clients_) close_fd(c.fd);
}

bool SocketServer::poll_once() {
    std::vector<pollfd>& fds = fds_;  // kept across calls: no allocation once it has grown
    fds.clear();
    fds.push_back({wake_fd_, POLLIN, 0});
    fds.push_back({listen_fd_, POLLIN, 0});
    fds.push_back({lanes_.wake_fd(), POLLIN, 0});
    fds.push_back({hub_ != nullptr ? hub_->wake_fd() : -1, POLLIN, 0});  // poll skips a negative fd
    constexpr std::size_t kFirstClient = 4;
    for (const Client& c : clients_) {
        // A subscriber is always read (its hang-up ends the stream), and written when it has lines.
        const short ev = c.subscribed ? static_cast<short>(POLLIN | (c.out.empty() ? 0 : POLLOUT))
                         : c.in_flight ? 0
                         : !c.out.empty() ? POLLOUT
                                          : POLLIN;
        fds.push_back({c.fd, ev, 0});
    }
    if (::poll(fds.data(), fds.size(), timeout_ms(Clock::now())) < 0) {
        if (errno == EINTR) return true;
        spdlog::error("control socket {}: poll: {}; retrying", path_, errno_text(errno));
        ::usleep(100000);  // ENOMEM and the like: do not spin
        return true;
    }
    if (fds[0].revents != 0) return false;  // stop()
    if (fds[2].revents & POLLIN) collect();
    if (fds[3].revents & POLLIN) {
        hub_->drain_wake();
        stream_all();
    }
    for (std::size_t i = 0; i < clients_.size(); ++i) {
        Client& c = clients_[i];
        const short rev = fds[i + kFirstClient].revents;
        if (c.subscribed) {
            if (rev & POLLOUT) flush(c);
            if (!c.dead && (rev & (POLLIN | POLLHUP | POLLERR))) receive(c);
        } else if (rev & POLLOUT) {
            flush(c);
        } else if (rev & (POLLIN | POLLHUP | POLLERR)) {
            receive(c);
        }
        if (!c.dead && !c.out.empty()) flush(c);  // most replies fit the socket buffer at once
        if (!c.dead) expire(c, Clock::now());
    }
    for (Client& c : clients_)
        if (c.dead) close_fd(c.fd);
    std::erase_if(clients_, [](const Client& c) { return c.fd < 0; });
    if (fds[1].revents & POLLIN) accept_all();
    return true;
}

SocketServer::Clock::time_point SocketServer::idle_since(const Client& c) const noexcept {
    return c.in.empty() ? c.last_activity : c.line_started;
}

int SocketServer::timeout_ms(Clock::time_point now) const {
    int ms = -1;
    for (const Client& c : clients_) {
        if (c.in_flight || (c.subscribed && c.out.empty())) continue;
        const auto since = c.out.empty() ? idle_since(c) : c.last_activity;
        const auto left = std::chrono::ceil<std::chrono::milliseconds>(since + limits_.client_timeout - now);
        const int m = static_cast<int>(std::clamp<std::int64_t>(left.count(), 0, 60000));
        ms = ms < 0 ? m : std::min(ms, m);
    }
    return ms;
}

void SocketServer::expire(Client& c, Clock::time_point now) {
    // A subscriber with nothing to read is waiting for the stream, not idle.
    if (c.in_flight || (c.subscribed && c.out.empty())) return;
    const auto since = c.out.empty() ? idle_since(c) : c.last_activity;
    if (now - since < limits_.client_timeout) return;
    if (!c.in.empty() && c.out.empty())
        send_and_forget(c.fd, refusal("timed out waiting for the end of the request line; closing the connection"));
    c.dead = true;
}

void SocketServer::accept_all() {
    for (;;) {
        const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
        if (fd < 0) {
            // EAGAIN: drained. EMFILE and friends: leave the rest in the backlog for now.
            if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR && errno != ECONNABORTED)
                spdlog::warn("control socket {}: accept: {}", path_, errno_text(errno));
            if (errno == EINTR || errno == ECONNABORTED) continue;
            return;
        }
        if (!admit()) {
            send_and_forget(fd, refusal("too many control clients (" + std::to_string(limits_.max_clients) +
                                        "); try again"));
            ::close(fd);
            continue;
        }
        Client c;
        c.fd = fd;
        c.id = next_id_++;
        c.origin = peer_of(fd);
        c.last_activity = Clock::now();
        clients_.push_back(std::move(c));
    }
}

bool SocketServer::admit() {
    if (clients_.size() < limits_.max_clients) return true;
    const auto now = Clock::now();
    Client* idlest = nullptr;
    for (Client& c : clients_) {
        if (c.subscribed || c.in_flight || !c.out.empty() || now - idle_since(c) < limits_.evict_idle_after) continue;
        if (idlest == nullptr || idle_since(c) < idle_since(*idlest)) idlest = &c;
    }
    if (idlest == nullptr) return false;
    send_and_forget(idlest->fd, refusal("closed to make room for a new client (this one was idle)"));
    close_fd(idlest->fd);
    std::erase_if(clients_, [](const Client& c) { return c.fd < 0; });
    return true;
}

void SocketServer::receive(Client& c) {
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
    if (c.subscribed) return;  // a subscriber's bytes are read and discarded; they are not reading
    const auto now = Clock::now();
    if (c.in.empty()) c.line_started = now;
    c.in.append(buf, static_cast<std::size_t>(n));
    c.last_activity = now;
    advance(c);
}

// Turns complete lines into replies, one at a time: the next line waits until the
// previous reply has gone, so a client that pipelines without reading is throttled.
void SocketServer::advance(Client& c) {
    if (c.subscribed) return;  // the stream is all it gets now
    while (c.out.empty() && !c.in_flight && !c.close_after_flush) {
        const std::size_t nl = c.in.find('\n');
        if (nl == std::string::npos ? c.in.size() > limits_.max_line : nl > limits_.max_line) {
            c.out = refusal("request line longer than " + std::to_string(limits_.max_line) +
                            " bytes; closing the connection");
            c.out_sent = 0;
            c.close_after_flush = true;
            c.in.clear();
            return;
        }
        if (nl == std::string::npos) return;
        std::string line = c.in.substr(0, nl);
        c.in.erase(0, nl + 1);
        c.line_started = Clock::now();  // the rest, if any, is the next line
        const RequestLane lane = request_lane(line);
        if (lane == RequestLane::Subscribe) {
            subscribe(c, line);
            return;
        }
        if (lane != RequestLane::Immediate) {
            c.in_flight = true;
            lanes_.submit(lane, c.id, std::move(line), c.origin);
            return;
        }
        c.out = encode_reply(dispatch(handler_, line, c.origin));
        c.out_sent = 0;
    }
}

std::size_t SocketServer::subscribers() const noexcept {
    std::size_t n = 0;
    for (const Client& c : clients_) n += c.subscribed && !c.dead ? 1 : 0;
    return n;
}

void SocketServer::subscribe(Client& c, const std::string& line) {
    c.out_sent = 0;
    if (hub_ == nullptr) {  // dispatch checks the fields, then says there is no stream here
        c.out = encode_reply(dispatch(handler_, line, c.origin));
        return;
    }
    Reply r = check_subscribe(line);
    if (r.ok && subscribers() >= limits_.max_subscribers) {
        r.ok = false;
        r.error = "too many telemetry subscribers (" + std::to_string(limits_.max_subscribers) +
                  " at once); try again later";
    }
    if (!r.ok) {
        c.out = encode_reply(r);
        return;
    }
    const TelemetryStreamInfo& info = hub_->info();
    r.data = {{"stream", "telemetry"}, {"rate_hz", info.rate_hz}, {"points_hz", info.points_hz}, {"frame_hz", info.frame_hz}};
    c.out = encode_reply(r);
    c.subscribed = true;
    c.seq = hub_->last_seq();  // from now on: no history
    c.missed = 0;
    c.in.clear();
    c.last_activity = Clock::now();
}

void SocketServer::stream_all() {
    for (Client& c : clients_)
        if (c.subscribed && !c.dead) stream(c);
}

void SocketServer::stream(Client& c) {
    std::uint64_t missed = 0;
    c.seq = hub_->since(c.seq, batch_, missed);
    c.missed += missed;
    const auto now = Clock::now();
    for (const TelemetryHub::Line& line : batch_) queue_line(c, *line, now);
    batch_.clear();
}

// Appends one line to a subscriber's unsent bytes, unless that would take them past the
// backlog cap: then the line is lost to this subscriber alone (counted, and a gap line
// goes before the next one it gets).
void SocketServer::queue_line(Client& c, const std::string& line, Clock::time_point now) {
    constexpr std::size_t kGapRoom = 48;  // a gap line's worst size
    const std::size_t backlog = c.out.size() - c.out_sent;
    if (backlog + line.size() + 1 + (c.missed > 0 ? kGapRoom : 0) > limits_.max_subscriber_backlog) {
        ++c.missed;
        return;
    }
    if (c.out.empty()) {
        c.out_sent = 0;
        c.last_activity = now;  // its read timeout runs from when it has something to read
    } else if (c.out_sent >= c.out.size() / 2) {
        c.out.erase(0, c.out_sent);  // a slow reader never catches up fully: keep the buffer bounded
        c.out_sent = 0;
    }
    if (c.missed > 0) {
        c.out += gap_line(c.missed);
        c.out += '\n';
        c.missed = 0;
    }
    c.out += line;
    c.out += '\n';
}

void SocketServer::collect() {
    for (Finished& f : lanes_.take_finished()) {
        for (Client& c : clients_) {
            if (c.id != f.client) continue;  // a client that left before its reply: dropped
            c.in_flight = false;
            c.out = std::move(f.reply);
            c.out_sent = 0;
            c.last_activity = Clock::now();
        }
    }
}

void SocketServer::flush(Client& c) {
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
}

}  // namespace suspd::daemon::detail
