// The control socket's server thread (see control_socket.hpp).
#include "suspd/service/control_socket.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <filesystem>
#include <grp.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <system_error>
#include <unistd.h>
#include <utility>
#include <vector>

#include "suspd/protocol/control_protocol.hpp"
#include "suspd/protocol/socket_util.hpp"
#include "socket_server.hpp"

namespace suspd::daemon {
namespace {

using Clock = std::chrono::steady_clock;

[[noreturn]] void fail(const std::string& what, int e) { throw std::runtime_error(what + ": " + errno_text(e)); }

// True if some process accepts connections on the socket file at `path`.
bool socket_is_live(const std::string& path) {
    sockaddr_un addr;
    if (!fill_unix_address(path, addr)) return false;
    const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    if (fd < 0) return false;
    const int rc = ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr));
    const int e = errno;
    ::close(fd);
    // EAGAIN: a listener whose backlog is full is still a listener.
    return rc == 0 || e == EAGAIN || e == EINPROGRESS;
}

gid_t group_id(const std::string& name, const std::string& path) {
    long hint = ::sysconf(_SC_GETGR_R_SIZE_MAX);
    std::vector<char> buf(hint > 0 ? static_cast<std::size_t>(hint) : 16384);
    group gr{};
    group* found = nullptr;
    int rc = 0;
    while ((rc = ::getgrnam_r(name.c_str(), &gr, buf.data(), buf.size(), &found)) == ERANGE) buf.resize(buf.size() * 2);
    if (rc != 0) fail("control socket " + path + ": cannot look up group \"" + name + "\"", rc);
    if (found == nullptr) throw std::runtime_error("control socket " + path + ": no such group \"" + name + "\"");
    return gr.gr_gid;
}

}  // namespace

// ---------------------------------------------------------------- server

ControlSocket::ControlSocket(std::string path, CommandHandler& loop, std::string group, ControlSocketLimits limits,
                             TelemetryHub* hub)
    : path_(std::move(path)), loop_(loop), group_(std::move(group)), limits_(limits), hub_(hub) {}

ControlSocket::~ControlSocket() { stop(); }

void ControlSocket::start() {
    if (running()) throw std::runtime_error("control socket " + path_ + ": already started");
    // The socket is bound under a temporary name, given its mode and group, then renamed
    // onto `path`: it never appears there with looser permissions, and a stale socket file
    // is replaced atomically.
    const std::string tmp = path_ + ".new";
    sockaddr_un addr;
    if (path_.empty() || !fill_unix_address(tmp, addr))
        throw std::runtime_error("control socket path \"" + path_ + "\" is empty or too long (at most " +
                                 std::to_string(sizeof(addr.sun_path) - 1 - 4) + " bytes)");

    const std::filesystem::path parent = std::filesystem::path(path_).parent_path();
    if (!parent.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(parent, ec);
        if (ec) throw std::runtime_error("control socket " + path_ + ": cannot create directory " + parent.string() +
                                         ": " + ec.message());
    }
    for (const std::string& p : {path_, tmp}) {
        struct stat st {};
        if (::lstat(p.c_str(), &st) != 0) {
            if (errno != ENOENT) fail("control socket " + path_ + ": cannot stat " + p, errno);
            continue;
        }
        if (!S_ISSOCK(st.st_mode))
            throw std::runtime_error("control socket " + path_ + ": refusing to replace " + p +
                                     ", which exists and is not a socket");
        if (socket_is_live(p))
            throw std::runtime_error("control socket " + path_ + " is in use by another process (is suspd already running?)");
    }
    if (::unlink(tmp.c_str()) != 0 && errno != ENOENT) fail("control socket " + path_ + ": cannot remove stale " + tmp, errno);

    const gid_t gid = group_.empty() ? static_cast<gid_t>(-1) : group_id(group_, path_);
    try {
        wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
        if (wake_fd_ < 0) fail("control socket " + path_ + ": eventfd", errno);
        listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
        if (listen_fd_ < 0) fail("control socket " + path_ + ": socket", errno);
        if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0)
            fail("control socket " + path_ + ": cannot bind " + tmp, errno);
        if (::chmod(tmp.c_str(), 0660) != 0) fail("control socket " + path_ + ": cannot chmod 0660", errno);
        // A new file takes the process's group: chown only when another group is asked for, so
        // under the unit (Group=suspd, socket.group: suspd) the syscall filter may deny chown.
        struct stat made {};
        if (::stat(tmp.c_str(), &made) != 0) fail("control socket " + path_ + ": cannot stat " + tmp, errno);
        if (!group_.empty() && made.st_gid != gid && ::chown(tmp.c_str(), static_cast<uid_t>(-1), gid) != 0) {
            const int e = errno;
            if (e == EPERM)
                throw std::runtime_error("control socket " + path_ + ": cannot give it to group \"" + group_ +
                                         "\": this process is not a member of that group (run suspd with Group=" +
                                         group_ + " or SupplementaryGroups=" + group_ +
                                         "), or a SystemCallFilter= denies chown (suspd.service allows "
                                         "none: socket.group must be its Group=)");
            fail("control socket " + path_ + ": cannot chown to group \"" + group_ + "\"", e);
        }
        if (::listen(listen_fd_, 16) != 0) fail("control socket " + path_ + ": listen", errno);
        if (::rename(tmp.c_str(), path_.c_str()) != 0) fail("control socket " + path_ + ": cannot rename " + tmp, errno);
        struct stat st {};
        if (::lstat(path_.c_str(), &st) != 0) fail("control socket " + path_ + ": cannot stat", errno);
        dev_ = st.st_dev;
        ino_ = st.st_ino;
        thread_ = std::thread([this] { serve(); });
    } catch (...) {
        ::unlink(tmp.c_str());
        if (ino_ != 0) ::unlink(path_.c_str());
        ino_ = 0;
        close_fd(listen_fd_);
        close_fd(wake_fd_);
        throw;
    }
}

void ControlSocket::stop() noexcept {
    if (thread_.joinable()) {
        const std::uint64_t one = 1;
        [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof(one));
        thread_.join();
    }
    close_fd(listen_fd_);
    close_fd(wake_fd_);
    // Remove the file only if it is still the socket we created (a successor may own `path`).
    struct stat st {};
    if (ino_ != 0 && ::lstat(path_.c_str(), &st) == 0 && st.st_dev == dev_ && st.st_ino == ino_) ::unlink(path_.c_str());
    ino_ = 0;
}

void ControlSocket::serve() noexcept {
    try {
        detail::SocketServer(listen_fd_, wake_fd_, path_, loop_, limits_, hub_).run();
    } catch (const std::exception& e) {
        spdlog::critical("control socket {}: server failed to start: {}", path_, e.what());
    }
}

}  // namespace suspd::daemon
