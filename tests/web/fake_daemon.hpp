// A stand-in for the daemon's control socket in the web tests: answers status, replies to
// state-changing commands with {"ok":true,"data":{"tick":42}} (remembering the lines), and
// streams frame and stats lines to a subscriber every 10 ms. Enough of the wire format
// (the subscribe reply, then '\n'-terminated lines) to drive `suspd web` without a loop.
#pragma once
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace suspd::test {

class FakeDaemon {
public:
    explicit FakeDaemon(std::string path) : path_(std::move(path)) {
        ::unlink(path_.c_str());
        listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
        sockaddr_un a{};
        a.sun_family = AF_UNIX;
        path_.copy(a.sun_path, sizeof(a.sun_path) - 1);
        if (listen_fd_ < 0 || ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 ||
            ::listen(listen_fd_, 16) != 0)
            throw std::runtime_error("fake daemon: cannot listen on " + path_);
        stop_fd_ = ::eventfd(0, EFD_CLOEXEC);
        accept_ = std::thread([this] { accept_loop(); });
    }
    ~FakeDaemon() {
        const std::uint64_t one = 1;
        (void)!::write(stop_fd_, &one, sizeof(one));
        accept_.join();
        for (auto& t : conns_) t.join();
        ::close(listen_fd_);
        ::close(stop_fd_);
        ::unlink(path_.c_str());
    }
    FakeDaemon(const FakeDaemon&) = delete;
    FakeDaemon& operator=(const FakeDaemon&) = delete;

    std::vector<std::string> commands() {
        std::lock_guard l(m_);
        return commands_;
    }
    int subscribers() const { return subscribers_.load(); }
    std::uint64_t frames_sent() const { return seq_.load(); }
    // A subscribe request is refused with this text (empty: accepted).
    void refuse_subscribe(std::string why) {
        std::lock_guard l(m_);
        refuse_ = std::move(why);
    }

private:
    void accept_loop() {
        for (;;) {
            pollfd p[2] = {{listen_fd_, POLLIN, 0}, {stop_fd_, POLLIN, 0}};
            if (::poll(p, 2, -1) < 0) continue;
            if (p[1].revents) return;
            const int c = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
            if (c >= 0) conns_.emplace_back([this, c] { serve(c); });
        }
    }
    bool stopping() {
        pollfd p{stop_fd_, POLLIN, 0};
        return ::poll(&p, 1, 0) > 0;
    }
    static bool send_line(int fd, const std::string& s) {
        const std::string l = s + "\n";
        return ::send(fd, l.data(), l.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(l.size());
    }
    void serve(int fd) {
        std::string buf;
        char tmp[4096];
        while (buf.find('\n') == std::string::npos) {
            pollfd p[2] = {{fd, POLLIN, 0}, {stop_fd_, POLLIN, 0}};
            ::poll(p, 2, -1);
            if (p[1].revents) return (void)::close(fd);
            const ssize_t n = ::recv(fd, tmp, sizeof(tmp), 0);
            if (n <= 0) return (void)::close(fd);
            buf.append(tmp, static_cast<std::size_t>(n));
        }
        const std::string line = buf.substr(0, buf.find('\n'));
        const auto j = nlohmann::json::parse(line, nullptr, false);
        const std::string cmd = j.is_object() ? j.value("cmd", "") : "";
        if (cmd == "status") {
            send_line(fd, R"({"ok":true,"data":{"state":"IDLE","tick":1234,"controller":"smc-ndob"}})");
        } else if (cmd == "subscribe") {
            std::string refuse;
            {
                std::lock_guard l(m_);
                refuse = refuse_;
            }
            if (!refuse.empty()) {
                send_line(fd, nlohmann::json{{"ok", false}, {"error", refuse}}.dump());
            } else {
                send_line(fd, R"({"ok":true,"data":{"stream":"telemetry","rate_hz":1000,"points_hz":200,"frame_hz":20}})");
                ++subscribers_;
                while (!stopping()) {
                    const std::uint64_t s = ++seq_;
                    const std::string frame = "{\"kind\":\"frame\",\"seq\":" + std::to_string(s) + ",\"tick\":" +
                                              std::to_string(s * 50) + ",\"t\":[0.0],\"acc\":{\"min\":[0],\"max\":[1]}}";
                    if (!send_line(fd, frame)) break;
                    if (s % 10 == 0 && !send_line(fd, "{\"kind\":\"stats\",\"seq\":" + std::to_string(s) + "}")) break;
                    std::this_thread::sleep_for(std::chrono::milliseconds(10));
                }
                --subscribers_;
            }
        } else {
            {
                std::lock_guard l(m_);
                commands_.push_back(line);
            }
            send_line(fd, R"({"ok":true,"data":{"tick":42}})");
        }
        ::close(fd);
    }

    std::string path_;
    int listen_fd_ = -1, stop_fd_ = -1;
    std::thread accept_;
    std::vector<std::thread> conns_;  // touched by the accept thread only, joined after it
    std::mutex m_;
    std::vector<std::string> commands_;
    std::string refuse_;
    std::atomic<int> subscribers_{0};
    std::atomic<std::uint64_t> seq_{0};
};

}  // namespace suspd::test
