#include "suspd/web/daemon_link.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <stdexcept>

#include "suspd/protocol/control_client.hpp"
#include "suspd/protocol/control_protocol.hpp"
#include "suspd/protocol/socket_util.hpp"

namespace suspd::web {

namespace {

using Clock = std::chrono::steady_clock;
using daemon::errno_text;

// A line longer than this is not telemetry: drop the connection rather than grow forever.
constexpr std::size_t kMaxLine = 4u << 20;
// Frames come at frame_hz while the daemon runs: this long without a line, it is stuck.
constexpr std::chrono::seconds kSilence{10};

struct Fd {
    int fd = -1;
    ~Fd() { daemon::close_fd(fd); }
};

}  // namespace

DaemonLink::DaemonLink(DaemonLinkOptions opt, EventFanout& out) : opt_(std::move(opt)), out_(out) {
    wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
    if (wake_fd_ < 0) throw std::runtime_error("eventfd: " + errno_text(errno));
}

DaemonLink::~DaemonLink() {
    stop();
    daemon::close_fd(wake_fd_);
}

void DaemonLink::start() {
    sub_ = std::thread([this] { subscription_thread(); });
    status_ = std::thread([this] { status_thread(); });
}

void DaemonLink::stop() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    cv_.notify_all();
    const std::uint64_t one = 1;
    if (wake_fd_ >= 0) (void)!::write(wake_fd_, &one, sizeof(one));
    if (sub_.joinable()) sub_.join();
    if (status_.joinable()) status_.join();
}

bool DaemonLink::sleep_for(std::chrono::milliseconds d) {
    std::unique_lock lock(mutex_);
    return !cv_.wait_for(lock, d, [&] { return stop_; });
}

void DaemonLink::set_link(bool connected, const std::string& error) {
    {
        std::lock_guard lock(mutex_);
        if (link_known_ && link_connected_ == connected && link_error_ == error) return;
        link_known_ = true;
        link_connected_ = connected;
        link_error_ = error;
    }
    connected_ = connected;
    if (connected)
        spdlog::info("subscribed to the daemon's telemetry on {}", opt_.socket_path);
    else
        spdlog::warn("no telemetry from the daemon on {}: {} (retrying every {} ms)", opt_.socket_path, error,
                     opt_.retry.count());
    const nlohmann::json j{{"connected", connected}, {"socket", opt_.socket_path}, {"error", error}};
    out_.publish("link", j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), true);
}

void DaemonLink::subscription_thread() {
    while (sleep_for(std::chrono::milliseconds(0))) {
        std::string why = "the daemon closed the connection";
        try {
            run_subscription();
        } catch (const std::exception& e) {
            why = e.what();
        }
        {
            std::lock_guard lock(mutex_);
            if (stop_) break;
        }
        set_link(false, why);
        if (!sleep_for(opt_.retry)) break;
    }
}

void DaemonLink::run_subscription() {
    sockaddr_un addr;
    if (!daemon::fill_unix_address(opt_.socket_path, addr))
        throw std::runtime_error("control socket path \"" + opt_.socket_path + "\" is empty or too long");
    Fd s;
    s.fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (s.fd < 0) throw std::runtime_error("socket: " + errno_text(errno));
    if (::connect(s.fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0)
        throw std::runtime_error("cannot connect to " + opt_.socket_path + ": " + errno_text(errno) +
                                 " (suspd may not be running)");
    const std::string req = daemon::encode_request({{"cmd", "subscribe"}});
    if (::send(s.fd, req.data(), req.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(req.size()))
        throw std::runtime_error("sending to " + opt_.socket_path + ": " + errno_text(errno));

    std::string pending;
    bool replied = false;
    auto deadline = Clock::now() + opt_.timeout;
    char buf[65536];
    for (;;) {
        // Every complete line first.
        std::size_t start = 0;
        for (std::size_t nl; (nl = pending.find('\n', start)) != std::string::npos; start = nl + 1) {
            std::string_view line(pending.data() + start, nl - start);
            if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
            if (!replied) {
                const daemon::Reply r = daemon::parse_reply(std::string(line));
                if (!r.ok) throw std::runtime_error("the daemon refused the subscription: " + r.error);
                replied = true;
                set_link(true, "");
                continue;
            }
            const nlohmann::json j = nlohmann::json::parse(line.begin(), line.end(), nullptr, false);
            if (!j.is_object()) continue;
            const auto kind = j.find("kind");
            if (kind == j.end() || !kind->is_string()) continue;
            const std::string& k = kind->get_ref<const std::string&>();
            // Kinds this page knows; a newer daemon's others are not forwarded.
            if (k == "frame" || k == "stats" || k == "gap") out_.publish(k, std::string(line));
        }
        pending.erase(0, start);
        if (pending.size() > kMaxLine) throw std::runtime_error("a line from the daemon is longer than 4 MiB");
        if (replied) deadline = Clock::now() + kSilence;

        const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now()).count();
        if (left <= 0)
            throw std::runtime_error(replied ? "the daemon sent nothing for 10 s" : "the daemon did not answer subscribe");
        pollfd p[2] = {{s.fd, POLLIN, 0}, {wake_fd_, POLLIN, 0}};
        const int rc = ::poll(p, 2, static_cast<int>(std::min<long long>(left, 60000)));
        if (rc < 0) {
            if (errno == EINTR) continue;
            throw std::runtime_error("poll: " + errno_text(errno));
        }
        if (p[1].revents != 0) return;  // stopping
        if (rc == 0) continue;
        const ssize_t n = ::recv(s.fd, buf, sizeof(buf), MSG_DONTWAIT);
        if (n == 0) throw std::runtime_error(replied ? "the daemon closed the connection" : "the daemon closed the connection before replying");
        if (n < 0) {
            if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) continue;
            throw std::runtime_error("reading from " + opt_.socket_path + ": " + errno_text(errno));
        }
        pending.append(buf, static_cast<std::size_t>(n));
    }
}

void DaemonLink::status_thread() {
    const std::string req = daemon::encode_request({{"cmd", "status"}});
    do {
        try {
            daemon::ControlClient c(opt_.socket_path, opt_.timeout);
            const daemon::Reply r = daemon::parse_reply(c.request(req));
            if (r.ok) out_.publish("status", r.data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), true);
        } catch (const std::exception&) {
            // The subscription's link events say the daemon is away; nothing to add here.
        }
    } while (sleep_for(opt_.status_period));
}

}  // namespace suspd::web
