// The control socket: a Unix stream socket (mode 0660) on which suspctl, or anything that
// writes a line of JSON, asks the running daemon for status and changes (control_protocol.hpp).
// The client end that suspctl uses is suspd/protocol/control_client.hpp.
//
// \note Not real-time. The server is one ordinary thread multiplexing every client with
// poll(). It answers status itself and hands every other request to a worker lane (loop
// commands, file work: see request_lanes.hpp), so neither a stalled loop nor a slow file
// holds the socket up; the loop is reached only through its lock-free mailbox. A slow,
// silent or hostile client only costs itself: sockets are non-blocking, lines are
// size-limited, and a client that dawdles past the timeouts is disconnected. Every
// request carries its peer's uid and pid (SO_PEERCRED) as its Origin.
#pragma once
#include <chrono>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <sys/types.h>
#include <thread>

#include "suspd/protocol/command_handler.hpp"

namespace suspd::daemon {

struct ControlSocketLimits {
    std::size_t max_line = 64 * 1024;  // longest request line (bytes, without '\n'); longer: error, closed
    std::size_t max_clients = 16;      // more at once are told so and closed
    // A client is disconnected after this long idle, after this long since the first byte
    // of a line it has not finished (sending one byte every few seconds keeps no slot), or
    // with a reply pending, this long without reading any of it. With a partial line
    // pending it is told why first. A request being worked on does not count.
    std::chrono::milliseconds client_timeout{10000};
    // When every slot is taken, a client idle (or stuck mid-line) for this long is closed
    // to admit the newcomer, so idle connections cannot lock suspctl out.
    std::chrono::milliseconds evict_idle_after{1000};
    // Telemetry subscribers (subscribe, control_protocol.hpp): at most this many at once (they
    // count toward max_clients, and are never evicted as idle), each with at most this many
    // bytes sent to it and not yet read; lines beyond are lost to it (a gap line says how many).
    std::size_t max_subscribers = 8;
    std::size_t max_subscriber_backlog = 256 * 1024;
};

class TelemetryHub;

class ControlSocket {
public:
    // `group`: chown the socket to this group (by name) so its members may connect; empty:
    // leave the daemon's group. `hub`: the telemetry its subscribers are streamed (null: subscribe
    // is refused); it outlives the socket. Nothing happens until start().
    ControlSocket(std::string path, CommandHandler& loop, std::string group = {}, ControlSocketLimits limits = {},
                  TelemetryHub* hub = nullptr);
    ~ControlSocket();  // stop()
    ControlSocket(const ControlSocket&) = delete;
    ControlSocket& operator=(const ControlSocket&) = delete;

    // Creates the parent directory if missing, removes a stale socket file (refuses a live
    // socket another process is serving, and any file that is not a socket), binds, sets
    // mode 0660 (and the group) before the socket appears at `path`, listens and starts the
    // server thread. Throws std::runtime_error naming the path and the errno text.
    void start();
    // Wakes the server, joins it, closes every client and removes the socket file (if it is
    // still ours). Idempotent; safe if start() was never called or failed.
    void stop() noexcept;

    const std::string& path() const noexcept { return path_; }
    bool running() const noexcept { return thread_.joinable(); }

private:
    void serve() noexcept;  // the server thread

    std::string path_;
    CommandHandler& loop_;
    std::string group_;
    ControlSocketLimits limits_;
    TelemetryHub* hub_;
    int listen_fd_ = -1;
    int wake_fd_ = -1;  // eventfd: stop() writes, the server's poll() wakes
    dev_t dev_ = 0;     // identity of the socket file we created, so stop() removes only ours
    ino_t ino_ = 0;
    std::thread thread_;
};

}  // namespace suspd::daemon
