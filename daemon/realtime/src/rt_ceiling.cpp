// The real-time priority ceiling of an unprivileged process (RLIMIT_RTPRIO), checked
// before anything is touched, and the capability query it needs.
#include <linux/capability.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "suspd/realtime/rt_setup.hpp"

namespace suspd::daemon {

bool has_capability(int cap) noexcept {
    if (cap < 0 || cap >= 64) return false;
    // capget(2) directly: libcap would be one more library for mlockall to pin.
    __user_cap_header_struct hdr{_LINUX_CAPABILITY_VERSION_3, 0};
    __user_cap_data_struct data[_LINUX_CAPABILITY_U32S_3] = {};
    if (::syscall(SYS_capget, &hdr, data) != 0) return false;
    const auto word = static_cast<unsigned>(cap) / 32, bit = static_cast<unsigned>(cap) % 32;
    return (data[word].effective & (1u << bit)) != 0;
}

PriorityCeiling priority_ceiling(int priority) noexcept {
    PriorityCeiling c;
    c.cap_sys_nice = has_capability(CAP_SYS_NICE);
    rlimit rl{};
    if (::getrlimit(RLIMIT_RTPRIO, &rl) != 0) return c;  // soft = hard = 0: refused unless privileged
    auto value = [](rlim_t v) { return v == RLIM_INFINITY ? -1L : static_cast<long>(v); };
    // The kernel checks the soft limit; raising it up to the hard one needs no privilege.
    if (!c.cap_sys_nice && rl.rlim_cur != RLIM_INFINITY && rl.rlim_cur < static_cast<rlim_t>(priority) &&
        rl.rlim_max > rl.rlim_cur) {
        rlimit up = rl;
        up.rlim_cur = rl.rlim_max;
        if (::setrlimit(RLIMIT_RTPRIO, &up) == 0) {
            rl = up;
            c.raised = true;
        }
    }
    c.soft = value(rl.rlim_cur);
    c.hard = value(rl.rlim_max);
    return c;
}

}  // namespace suspd::daemon
