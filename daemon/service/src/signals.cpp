// Blocked signals, taken synchronously through a signalfd.
#include "suspd/service/signals.hpp"

#include <pthread.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

namespace suspd::daemon {

namespace {
void set_error(std::string* error, const char* call, int err) {
    if (error) *error = std::string(call) + " failed: " + std::error_code(err, std::generic_category()).message();
}
}  // namespace

sigset_t daemon_signal_set() noexcept {
    sigset_t set;
    sigemptyset(&set);
    for (int s : {SIGTERM, SIGINT, SIGHUP, SIGQUIT}) sigaddset(&set, s);
    return set;
}

bool block_daemon_signals(std::string* error) {
    struct sigaction ign {};
    ign.sa_handler = SIG_IGN;
    sigemptyset(&ign.sa_mask);
    if (::sigaction(SIGPIPE, &ign, nullptr) != 0) {
        set_error(error, "sigaction(SIGPIPE, SIG_IGN)", errno);
        return false;
    }
    const sigset_t set = daemon_signal_set();
    // pthread_sigmask returns the error instead of setting errno. Threads created after
    // this inherit the mask, so only the signalfd ever sees these signals.
    if (const int rc = ::pthread_sigmask(SIG_BLOCK, &set, nullptr); rc != 0) {
        set_error(error, "pthread_sigmask(SIG_BLOCK)", rc);
        return false;
    }
    return true;
}

const char* signal_name(int signo) noexcept {
    switch (signo) {
        case SIGTERM: return "SIGTERM";
        case SIGINT: return "SIGINT";
        case SIGHUP: return "SIGHUP";
        case SIGQUIT: return "SIGQUIT";
        case SIGPIPE: return "SIGPIPE";
        default: return "signal";
    }
}

SignalFd::~SignalFd() { close(); }

SignalFd::SignalFd(SignalFd&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

SignalFd& SignalFd::operator=(SignalFd&& other) noexcept {
    if (this != &other) {
        close();
        fd_ = other.fd_;
        other.fd_ = -1;
    }
    return *this;
}

bool SignalFd::open(std::string* error) {
    close();
    const sigset_t set = daemon_signal_set();
    fd_ = ::signalfd(-1, &set, SFD_NONBLOCK | SFD_CLOEXEC);
    if (fd_ < 0) {
        set_error(error, "signalfd", errno);
        return false;
    }
    return true;
}

std::optional<ReceivedSignal> SignalFd::read() noexcept {
    if (fd_ < 0) return std::nullopt;
    signalfd_siginfo info{};
    while (true) {
        const ssize_t n = ::read(fd_, &info, sizeof info);
        if (n == static_cast<ssize_t>(sizeof info))
            return ReceivedSignal{static_cast<int>(info.ssi_signo), static_cast<pid_t>(info.ssi_pid)};
        if (n < 0 && errno == EINTR) continue;
        return std::nullopt;  // EAGAIN: nothing pending
    }
}

void SignalFd::close() noexcept {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
}

}  // namespace suspd::daemon
