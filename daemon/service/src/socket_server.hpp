// The control socket's server loop (ControlSocket's thread): accepts, reads lines, answers
// status at once, hands the rest to the request lanes and writes their replies back, and
// streams the telemetry hub's lines to the clients that subscribed.
#pragma once
#include <poll.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "request_lanes.hpp"
#include "suspd/protocol/command_handler.hpp"
#include "suspd/service/control_socket.hpp"
#include "suspd/service/telemetry_hub.hpp"

namespace suspd::daemon::detail {

class SocketServer {
public:
    // `hub` may be null: subscribe is refused then.
    SocketServer(int listen_fd, int wake_fd, const std::string& path, CommandHandler& handler,
                 const ControlSocketLimits& limits, TelemetryHub* hub = nullptr);
    void run() noexcept;  // until wake_fd becomes readable (ControlSocket::stop)

private:
    using Clock = std::chrono::steady_clock;
    struct Client {
        int fd = -1;
        std::uint64_t id = 0;
        Origin origin;
        std::string in;   // received bytes not yet consumed
        std::string out;  // reply bytes not yet sent
        std::size_t out_sent = 0;
        bool in_flight = false;          // a request of this client is in a lane
        bool close_after_flush = false;  // oversize line: say so, then hang up
        bool dead = false;
        // Subscribed: takes no more requests; `out` carries the stream from hub seq `seq` on.
        bool subscribed = false;
        std::uint64_t seq = 0;
        std::uint64_t missed = 0;  // lines lost to it since the last it got (a gap line is due)
        Clock::time_point last_activity{};
        Clock::time_point line_started{};  // first byte of the unfinished line in `in`
    };

    bool poll_once();  // false when stopped
    void accept_all();
    bool admit();      // a free slot, or one made by closing the longest-idle client
    void receive(Client& c);
    void flush(Client& c);
    void advance(Client& c);
    void collect();    // replies from the lanes
    void subscribe(Client& c, const std::string& line);
    void stream_all();  // the hub's new lines to every subscriber
    void stream(Client& c);
    void queue_line(Client& c, const std::string& line, Clock::time_point now);
    std::size_t subscribers() const noexcept;
    void expire(Client& c, Clock::time_point now);
    Clock::time_point idle_since(const Client& c) const noexcept;
    int timeout_ms(Clock::time_point now) const;

    int listen_fd_, wake_fd_;
    const std::string& path_;
    CommandHandler& handler_;
    ControlSocketLimits limits_;
    RequestLanes lanes_;
    TelemetryHub* hub_;
    std::vector<Client> clients_;
    std::vector<TelemetryHub::Line> batch_;  // kept across calls
    std::vector<pollfd> fds_;
    std::uint64_t next_id_ = 1;
};

}  // namespace suspd::daemon::detail
