// Helpers for the control socket's tests: a temporary directory, and a raw client that
// can send any bytes (the real client always sends well-formed lines).
#pragma once
#include <cerrno>
#include <filesystem>
#include <poll.h>
#include <stdexcept>
#include <string>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

namespace suspd::test {

class TempDir {
public:
    TempDir() {
        char tmpl[] = "/tmp/suspd-sock-XXXXXX";  // short: sun_path holds 107 bytes
        if (::mkdtemp(tmpl) == nullptr) throw std::runtime_error("mkdtemp failed");
        path_ = tmpl;
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    std::string operator/(const std::string& name) const { return path_ + "/" + name; }
    const std::string& path() const { return path_; }

private:
    std::string path_;
};

class RawConn {
public:
    explicit RawConn(const std::string& path) {
        fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
        sockaddr_un addr{};
        addr.sun_family = AF_UNIX;
        path.copy(addr.sun_path, sizeof(addr.sun_path) - 1);
        if (fd_ < 0 || ::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0)
            throw std::runtime_error("cannot connect to " + path);
    }
    ~RawConn() {
        if (fd_ >= 0) ::close(fd_);
    }
    RawConn(const RawConn&) = delete;
    RawConn& operator=(const RawConn&) = delete;

    // Sends all of `bytes`; false if the peer hung up first (EPIPE/ECONNRESET).
    bool send_all(const std::string& bytes) {
        for (std::size_t sent = 0; sent < bytes.size();) {
            const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
            if (n < 0) {
                if (errno == EINTR) continue;
                return false;
            }
            sent += static_cast<std::size_t>(n);
        }
        return true;
    }
    // The next line without its '\n'; "<eof>" if the server closed first, "<timeout>" if
    // nothing came within `guard_ms` (a guard against hanging the test, not a measurement).
    std::string read_line(int guard_ms = 5000) {
        for (;;) {
            if (const auto nl = buf_.find('\n'); nl != std::string::npos) {
                std::string line = buf_.substr(0, nl);
                buf_.erase(0, nl + 1);
                return line;
            }
            pollfd p{fd_, POLLIN, 0};
            if (::poll(&p, 1, guard_ms) <= 0) return "<timeout>";
            char b[4096];
            const ssize_t n = ::recv(fd_, b, sizeof(b), 0);
            if (n <= 0) return "<eof>";  // 0: orderly close; ECONNRESET: closed with our bytes unread
            buf_.append(b, static_cast<std::size_t>(n));
        }
    }

private:
    int fd_ = -1;
    std::string buf_;
};

}  // namespace suspd::test
