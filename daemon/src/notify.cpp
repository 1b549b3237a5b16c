// sd_notify wrappers and the watchdog ping policy.
#include "suspd/daemon/notify.hpp"

#include <systemd/sd-daemon.h>

#include <string>

namespace suspd::daemon {

namespace {

// sd_notify assignments are newline-separated: a newline inside the text would start a new one.
std::string one_line(std::string_view text) {
    std::string s(text);
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ' ';
    return s;
}

int send(const std::string& state) { return ::sd_notify(0, state.c_str()); }

}  // namespace

int notify_ready() { return send("READY=1"); }
int notify_status(std::string_view text) { return send("STATUS=" + one_line(text)); }
int notify_stopping() { return send("STOPPING=1"); }
int notify_watchdog() { return send("WATCHDOG=1"); }
int notify_ready_status(std::string_view text) { return send("READY=1\nSTATUS=" + one_line(text)); }

std::int64_t watchdog_ping_interval_ns() {
    std::uint64_t usec = 0;
    if (::sd_watchdog_enabled(0, &usec) <= 0 || usec == 0) return 0;
    // sd_watchdog_enabled(3): "ping at half the interval" leaves a full half as margin.
    return static_cast<std::int64_t>(usec) * 1000 / 2;
}

WatchdogPinger::WatchdogPinger(std::int64_t interval_ns, std::uint64_t tick0, std::int64_t t0_ns) noexcept
    : interval_ns_(interval_ns), last_tick_(tick0), last_ping_ns_(t0_ns) {}

bool WatchdogPinger::should_ping(std::uint64_t tick_now, std::int64_t now_ns) noexcept {
    if (interval_ns_ <= 0 || now_ns - last_ping_ns_ < interval_ns_) return false;
    if (tick_now == last_tick_) {
        ++withheld_;  // alive by the clock, stuck by the counter: let systemd's timer run out
        return false;
    }
    last_tick_ = tick_now;
    last_ping_ns_ = now_ns;
    ++pings_;
    return true;
}

}  // namespace suspd::daemon
