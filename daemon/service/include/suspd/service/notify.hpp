// systemd notification (sd_notify) and the watchdog ping policy.
//
// The wrappers return sd_notify's result: > 0 sent, 0 not running under systemd
// (NOTIFY_SOCKET unset, so nothing to do), < 0 a negative errno. None is real-time:
// call them from the main thread, never from the loop.
#pragma once
#include <cstdint>
#include <string_view>

namespace suspd::daemon {

int notify_ready();                       // READY=1
int notify_status(std::string_view text); // STATUS=text (newlines become spaces)
int notify_stopping();                    // STOPPING=1
int notify_watchdog();                    // WATCHDOG=1
// READY=1 and STATUS=text in one datagram, so the status is never seen without the readiness.
int notify_ready_status(std::string_view text);

// The ping period for this process: half of WATCHDOG_USEC, in ns, per sd_watchdog_enabled(3)
// (which also checks WATCHDOG_PID). 0 when the watchdog is not enabled for us.
std::int64_t watchdog_ping_interval_ns();

// Decides when to send WATCHDOG=1: at most once per interval, and only when the loop's
// tick counter has moved since the last ping. A main thread that is alive while the
// loop is stuck must not keep the service looking healthy: a timer alone proves nothing.
class WatchdogPinger {
public:
    // interval_ns <= 0: disabled (should_ping is always false). tick0/t0_ns: the counter
    // and time at start, so the first ping needs both a full interval and a tick.
    explicit WatchdogPinger(std::int64_t interval_ns, std::uint64_t tick0 = 0, std::int64_t t0_ns = 0) noexcept;

    // True when a ping is due now: the interval since the last ping has elapsed and
    // tick_now differs from the tick at the last ping. Records the ping when true.
    // \note Real-time: no allocation, no lock.
    bool should_ping(std::uint64_t tick_now, std::int64_t now_ns) noexcept;

    bool enabled() const noexcept { return interval_ns_ > 0; }
    std::int64_t interval_ns() const noexcept { return interval_ns_; }
    std::uint64_t pings() const noexcept { return pings_; }
    // Calls at which a ping was due by time but withheld because the tick had not moved.
    std::uint64_t withheld() const noexcept { return withheld_; }
    std::int64_t last_ping_ns() const noexcept { return last_ping_ns_; }

private:
    std::int64_t interval_ns_;
    std::uint64_t last_tick_;
    std::int64_t last_ping_ns_;
    std::uint64_t pings_ = 0, withheld_ = 0;
};

}  // namespace suspd::daemon
