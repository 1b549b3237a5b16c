// One daemon per configuration: an exclusive flock(2) on a lock file beside the control
// socket, taken before the card is touched, so a second `suspd run` (or a manual
// `suspd safe-output`) never zeroes the counters or writes the valve under a running
// daemon. The kernel drops the lock when the process dies, however it dies.
#pragma once
#include <string>
#include <sys/types.h>

namespace suspd::daemon {

class InstanceLock {
public:
    // Takes the lock on `path` (created if missing, with its directory). Throws
    // std::runtime_error naming the holder's pid when another process holds it.
    explicit InstanceLock(std::string path);
    ~InstanceLock();
    InstanceLock(const InstanceLock&) = delete;
    InstanceLock& operator=(const InstanceLock&) = delete;

    const std::string& path() const noexcept { return path_; }
    // The pid of a live process holding the lock on `path`, or 0 when nobody holds it.
    static pid_t holder(const std::string& path) noexcept;

private:
    std::string path_;
    int fd_ = -1;
};

// The lock file of a daemon whose control socket is `socket_path`.
std::string instance_lock_path(const std::string& socket_path);

}  // namespace suspd::daemon
