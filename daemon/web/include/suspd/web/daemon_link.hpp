// The web process's side of the control socket: one thread keeps a subscription
// ({"cmd":"subscribe"}) open and republishes each streamed line as an event (frame, stats,
// gap), reconnecting every second while the daemon is away; another asks for the status
// once a second on its own connection. Both publish into an EventFanout; "link" events
// ({"connected","socket","error"}) say when the subscription comes and goes.
//
// \note Not real-time: this is a separate, unprivileged process.
#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "suspd/web/event_fanout.hpp"

namespace suspd::web {

struct DaemonLinkOptions {
    std::string socket_path;
    std::chrono::milliseconds retry{1000};       // between reconnection attempts
    std::chrono::milliseconds status_period{1000};
    std::chrono::milliseconds timeout{2000};     // for a reply (subscribe, status)
};

class DaemonLink {
public:
    DaemonLink(DaemonLinkOptions opt, EventFanout& out);
    ~DaemonLink();  // stop()
    DaemonLink(const DaemonLink&) = delete;
    DaemonLink& operator=(const DaemonLink&) = delete;

    void start();
    void stop();  // wakes both threads and joins them
    bool connected() const { return connected_.load(); }

private:
    void subscription_thread();
    void status_thread();
    // One subscription, from connect to EOF or stop. Throws std::runtime_error with the reason.
    void run_subscription();
    void set_link(bool connected, const std::string& error);
    bool sleep_for(std::chrono::milliseconds d);  // false: stopping

    DaemonLinkOptions opt_;
    EventFanout& out_;
    std::atomic<bool> connected_{false};
    std::mutex mutex_;  // stop_, last link state
    std::condition_variable cv_;
    bool stop_ = false;
    bool link_known_ = false, link_connected_ = false;
    std::string link_error_;
    int wake_fd_ = -1;  // eventfd: readable when stopping (wakes the subscription's poll)
    std::thread sub_, status_;
};

}  // namespace suspd::web
