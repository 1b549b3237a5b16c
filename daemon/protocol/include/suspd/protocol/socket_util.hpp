// Small helpers both ends of the control socket share.
#pragma once
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <string>
#include <system_error>

namespace suspd::daemon {

inline std::string errno_text(int e) { return std::error_code(e, std::system_category()).message(); }

inline void close_fd(int& fd) noexcept {
    if (fd >= 0) ::close(fd);
    fd = -1;
}

// sun_path holds the path and its NUL; false if it does not fit.
inline bool fill_unix_address(const std::string& path, sockaddr_un& addr) noexcept {
    addr = {};
    addr.sun_family = AF_UNIX;
    if (path.empty() || path.size() >= sizeof(addr.sun_path)) return false;
    std::copy(path.begin(), path.end(), addr.sun_path);
    return true;
}

}  // namespace suspd::daemon
