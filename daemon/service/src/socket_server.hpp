// The control socket's server loop (ControlSocket's thread): accepts, reads lines, answers
// status at once, hands the rest to the request lanes and writes their replies back.
#pragma once
#include <poll.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "request_lanes.hpp"
#include "suspd/protocol/command_handler.hpp"
#include "suspd/service/control_socket.hpp"

namespace suspd::daemon::detail {

class SocketServer {
public:
    SocketServer(int listen_fd, int wake_fd, const std::string& path, CommandHandler& handler,
                 const ControlSocketLimits& limits);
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
    void expire(Client& c, Clock::time_point now);
    Clock::time_point idle_since(const Client& c) const noexcept;
    int timeout_ms(Clock::time_point now) const;

    int listen_fd_, wake_fd_;
    const std::string& path_;
    CommandHandler& handler_;
    ControlSocketLimits limits_;
    RequestLanes lanes_;
    std::vector<Client> clients_;
    std::vector<pollfd> fds_;
    std::uint64_t next_id_ = 1;
};

}  // namespace suspd::daemon::detail
