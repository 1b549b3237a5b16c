#include "suspd/service/instance_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "suspd/protocol/socket_util.hpp"

namespace suspd::daemon {

std::string instance_lock_path(const std::string& socket_path) { return socket_path + ".lock"; }

namespace {
pid_t read_pid(int fd) noexcept {
    char buf[32] = {};
    const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
    if (n <= 0) return 0;
    long pid = 0;
    return std::sscanf(buf, "%ld", &pid) == 1 && pid > 0 ? static_cast<pid_t>(pid) : 0;
}
}  // namespace

InstanceLock::InstanceLock(std::string path) : path_(std::move(path)) {
    const auto parent = std::filesystem::path(path_).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd_ < 0) throw std::runtime_error("lock file " + path_ + ": " + errno_text(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        const int e = errno;
        const pid_t other = read_pid(fd_);
        close_fd(fd_);
        if (e == EWOULDBLOCK)
            throw std::runtime_error("another suspd (pid " + std::to_string(other) + ") holds " + path_ +
                                     " and drives this bench; stop it first (systemctl stop suspd)");
        throw std::runtime_error("lock file " + path_ + ": " + errno_text(e));
    }
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd_, 0) == 0) {
        [[maybe_unused]] const ssize_t w = ::pwrite(fd_, pid.data(), pid.size(), 0);
    }
}

InstanceLock::~InstanceLock() {
    // The file stays: removing it would let a third process lock a fresh inode while a
    // second still waits on the old one.
    close_fd(fd_);
}

pid_t InstanceLock::holder(const std::string& path) noexcept {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
    if (fd < 0) return 0;
    const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
    pid_t pid = held ? read_pid(fd) : 0;
    if (held && pid == 0) pid = -1;  // held, but the pid is unreadable
    ::close(fd);
    return pid;
}

}  // namespace suspd::daemon
