#include "suspd/service/startup_checks.hpp"

#include <grp.h>
#include <linux/capability.h>
#include <pwd.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <system_error>
#include <vector>

#include "suspd/service/daemon.hpp"
#include "suspd/service/exit_codes.hpp"

namespace suspd::daemon {

namespace {

std::string limit_text(long v) { return v < 0 ? std::string("unlimited") : std::to_string(v); }

std::string user_name(uid_t uid) {
    std::vector<char> buf(16384);
    passwd pw{};
    passwd* found = nullptr;
    if (::getpwuid_r(uid, &pw, buf.data(), buf.size(), &found) == 0 && found != nullptr) return pw.pw_name;
    return "uid " + std::to_string(uid);
}

bool in_group(gid_t gid) {
    if (::getegid() == gid) return true;
    const int n = ::getgroups(0, nullptr);
    if (n <= 0) return false;
    std::vector<gid_t> groups(static_cast<std::size_t>(n));
    const int got = ::getgroups(n, groups.data());
    return got > 0 && std::find(groups.begin(), groups.begin() + got, gid) != groups.begin() + got;
}

}  // namespace

bool device_node_missing(const std::string& path) noexcept {
    struct stat st {};
    return ::stat(path.c_str(), &st) != 0 && (errno == ENOENT || errno == ENOTDIR);
}

std::string missing_card_message(const config::DaemonConfig& cfg, const std::string& backend_flag) {
    const std::string fix = backend_flag.empty()
                                ? "set `daq.backend: sim` in " + cfg.file + ", or pass --backend sim"
                                : "pass --backend sim instead of --backend " + backend_flag;
    return "the DAQ card is missing: " + cfg.channels.device + " does not exist (" +
           config::key_origin(cfg, "daq.device") + "). Is the " + cfg.channels.board +
           " installed and its driver loaded (`modprobe ni_pcimio`; `ls /dev/comedi*`)? To run on the "
           "simulated bench instead, " + fix;
}

std::string priority_ceiling_problem(const config::DaemonConfig& cfg, const PriorityCeiling& c,
                                     const std::string& backend) {
    const int p = cfg.loop.priority;
    // A simulated bench without any real-time grant (a desktop) has always run degraded;
    // a grant that is too low is a contradiction between the config and the unit.
    if (c.allows(p) || (backend != "comedi" && c.soft == 0)) return "";
    const std::string ps = std::to_string(p);
    std::string fix = c.soft >= 1 ? "lower loop.priority to " + limit_text(c.soft) + " or less, or raise" : "raise";
    return config::key_origin(cfg, "loop.priority") + " " + ps +
           " is above this process's real-time priority ceiling: RLIMIT_RTPRIO is " + limit_text(c.soft) +
           " (hard " + limit_text(c.hard) + ") and the process lacks CAP_SYS_NICE, so SCHED_FIFO " + ps +
           " would be refused. Fix: " + fix + " the systemd unit's LimitRTPRIO= to " + ps +
           " or more (suspd.service: LimitRTPRIO=80; from a shell: `prlimit --rtprio=" + ps +
           "`); --allow-degraded runs anyway, without real-time guarantees";
}

std::string socket_group_problem(const config::DaemonConfig& cfg) {
    const std::string& name = cfg.socket.group;
    if (name.empty()) return "";
    const std::string what = config::key_origin(cfg, "socket.group") + " \"" + name + "\"";
    std::vector<char> buf(16384);
    group gr{};
    group* found = nullptr;
    int rc = 0;
    while ((rc = ::getgrnam_r(name.c_str(), &gr, buf.data(), buf.size(), &found)) == ERANGE && buf.size() < (1u << 24))
        buf.resize(buf.size() * 2);
    if (rc != 0) return what + ": cannot look up the group: " + std::error_code(rc, std::generic_category()).message();
    if (found == nullptr)
        return what + ": no such group. Create it (the package's sysusers.d file creates group suspd: "
                      "`systemd-sysusers`), name an existing group, or set socket.group: \"\" to leave the "
                      "socket in the daemon's own group";
    if (in_group(gr.gr_gid) || has_capability(CAP_CHOWN)) return "";
    return what + ": this process (user " + user_name(::geteuid()) + ") is not a member of group " + name +
           ", so it cannot give the control socket to it. Run suspd as a member: the unit's Group=" + name +
           " or SupplementaryGroups=" + name + "; from a shell, `sudo usermod -aG " + name +
           " USER`, then log in again";
}

std::string check_before_start(const config::DaemonConfig& cfg, const DaemonOptions& opt) {
    const std::string backend = opt.backend.empty() ? cfg.backend : opt.backend;
    const bool on_card = backend == "comedi";
    if (!cfg.supervisor.enabled && on_card)
        throw StartupError(kExitBadInput, cfg.file + ": supervisor.enabled: false is refused on the card (the "
                                                     "supervisor is what makes the valve safe on a fault); only "
                                                     "the simulated bench may run without it");
    if (on_card && device_node_missing(cfg.channels.device))
        throw StartupError(kExitBadInput, missing_card_message(cfg, opt.backend));
    const PriorityCeiling ceiling = priority_ceiling(cfg.loop.priority);
    if (ceiling.raised)
        spdlog::info("RLIMIT_RTPRIO: soft limit raised to the hard limit {} for loop.priority {}",
                     limit_text(ceiling.soft), cfg.loop.priority);
    if (const std::string why = priority_ceiling_problem(cfg, ceiling, backend); !why.empty()) {
        if (!opt.allow_degraded) throw StartupError(kExitBadInput, why);
        spdlog::warn("RUNNING DEGRADED (--allow-degraded): {}", why);
    }
    if (const std::string why = socket_group_problem(cfg); !why.empty()) throw StartupError(kExitBadInput, why);
    return backend;
}

}  // namespace suspd::daemon
