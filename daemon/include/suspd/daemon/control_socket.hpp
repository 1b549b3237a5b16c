// The control socket: a Unix stream socket (mode 0660) on which suspctl, or anything that
// writes a line of JSON, asks the running daemon for status and changes (control_protocol.hpp).
// Also the client end that suspctl uses.
//
// \note Not real-time. The server is one ordinary thread multiplexing every client with
// poll(); it calls the LoopControl, whose methods return promptly and reach the loop through
// a lock-free mailbox, so no request can block the real-time loop. A slow, silent or hostile
// client only costs itself: sockets are non-blocking, lines are size-limited, and a client
// that stays silent or stops reading for longer than the timeout is disconnected.
#pragma once
#include <chrono>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <sys/types.h>
#include <thread>

#include "suspd/daemon/loop_control.hpp"

namespace suspd::daemon {

struct ControlSocketLimits {
    std::size_t max_line = 64 * 1024;  // longest request line (bytes, without '\n'); longer: error, closed
    std::size_t max_clients = 16;      // more at once are told so and closed
    // A client is disconnected after this long without sending a byte (or, with a reply
    // pending, without reading one); with a partial line pending it is told why first.
    std::chrono::milliseconds client_timeout{10000};
};

class ControlSocket {
public:
    // `group`: chown the socket to this group (by name) so its members may connect; empty:
    // leave the daemon's group. Nothing happens until start().
    ControlSocket(std::string path, LoopControl& loop, std::string group = {}, ControlSocketLimits limits = {});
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
    LoopControl& loop_;
    std::string group_;
    ControlSocketLimits limits_;
    int listen_fd_ = -1;
    int wake_fd_ = -1;  // eventfd: stop() writes, the server's poll() wakes
    dev_t dev_ = 0;     // identity of the socket file we created, so stop() removes only ours
    ino_t ino_ = 0;
    std::thread thread_;
};

// ---- Client end (suspctl, tests)

// Connecting failed, the server did not answer in time, or the connection broke.
class ControlClientError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class ControlClient {
public:
    // Connects to the socket at `path`, giving up after `timeout`. Throws ControlClientError
    // whose message names the path, the errno text and that suspd may not be running.
    ControlClient(const std::string& path, std::chrono::milliseconds timeout);
    ~ControlClient();
    ControlClient(const ControlClient&) = delete;
    ControlClient& operator=(const ControlClient&) = delete;

    // Sends one request line (a '\n' is added if missing) and returns the reply line
    // without its '\n'. Each call has `timeout` to complete. Throws ControlClientError.
    std::string request(std::string_view line);

private:
    std::string path_;
    std::chrono::milliseconds timeout_;
    int fd_ = -1;
    std::string pending_;  // bytes read past the last reply's '\n'
};

}  // namespace suspd::daemon
