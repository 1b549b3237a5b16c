// Synchronous signal handling: block the daemon's signals before any thread starts (so
// every thread inherits the mask and none is interrupted, the loop least of all), then
// read them from a signalfd in the main thread's poll loop.
#pragma once
#include <signal.h>
#include <sys/types.h>

#include <optional>
#include <string>

namespace suspd::daemon {

// SIGTERM, SIGINT, SIGHUP, SIGQUIT.
sigset_t daemon_signal_set() noexcept;

// Blocks daemon_signal_set() in the calling thread and sets SIGPIPE to SIG_IGN (a client
// closing the control socket then gives EPIPE, not death). Call in main() before any
// thread is created. False with *error set on failure.
bool block_daemon_signals(std::string* error = nullptr);

// Name for logs: "SIGTERM", ... ("signal N" for others).
const char* signal_name(int signo) noexcept;

struct ReceivedSignal {
    int signo = 0;
    pid_t sender_pid = 0;  // who sent it (0 for the kernel); worth logging for SIGTERM
};

// A non-blocking, close-on-exec signalfd for daemon_signal_set(). Poll fd() for POLLIN.
class SignalFd {
public:
    SignalFd() = default;
    ~SignalFd();
    SignalFd(SignalFd&& other) noexcept;
    SignalFd& operator=(SignalFd&& other) noexcept;
    SignalFd(const SignalFd&) = delete;
    SignalFd& operator=(const SignalFd&) = delete;

    // Creates the fd. The signals must already be blocked (block_daemon_signals), or they
    // would still be delivered the default way.
    bool open(std::string* error = nullptr);
    int fd() const noexcept { return fd_; }
    // One pending signal, or nullopt when none is pending (or on a read error).
    std::optional<ReceivedSignal> read() noexcept;
    void close() noexcept;

private:
    int fd_ = -1;
};

}  // namespace suspd::daemon
