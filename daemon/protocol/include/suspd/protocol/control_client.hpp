// The client end of the control socket (suspctl, tests): connect, send one request line,
// read one reply line, each within a timeout. Knows nothing of the daemon's internals.
#pragma once
#include <chrono>
#include <stdexcept>
#include <string>
#include <string_view>

namespace suspd::daemon {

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
    // The next line the server sends without its '\n' (after a subscribe: the stream's),
    // within `timeout`. Throws ControlClientError (also when the server closed).
    std::string read_line();

private:
    using Clock = std::chrono::steady_clock;
    void wait(short events, Clock::time_point deadline, const char* what);
    std::string next_line(Clock::time_point deadline, const char* what);

    std::string path_;
    std::chrono::milliseconds timeout_;
    int fd_ = -1;
    std::string pending_;  // bytes read past the last reply's '\n'
};

}  // namespace suspd::daemon
