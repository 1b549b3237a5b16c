// Real-time set-up steps and their diagnoses.
#include "suspd/realtime/rt_setup.hpp"

#include <alloca.h>
#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <system_error>

namespace suspd::daemon {

namespace {

// "EPERM (Operation not permitted)"
std::string errno_label(int err) {
    const char* name = ::strerrorname_np(err);
    std::string msg = std::error_code(err, std::generic_category()).message();
    return (name ? std::string(name) : "errno " + std::to_string(err)) + " (" + msg + ")";
}

std::string rlimit_text(int resource) {
    rlimit rl{};
    if (::getrlimit(resource, &rl) != 0) return "unknown";
    auto one = [](rlim_t v) { return v == RLIM_INFINITY ? std::string("unlimited") : std::to_string(v); };
    return "soft " + one(rl.rlim_cur) + ", hard " + one(rl.rlim_max);
}

std::string read_first_line(const char* path) {
    std::ifstream f(path);
    std::string line;
    if (f) std::getline(f, line);
    return line;
}

std::string cpu_list_text(const std::vector<int>& cpus) {
    std::string s;
    for (int c : cpus) {
        if (!s.empty()) s += ',';
        s += std::to_string(c);
    }
    return s;
}

RtStepResult ok_step(std::string step, std::string detail) { return {std::move(step), true, 0, std::move(detail)}; }
RtStepResult failed_step(std::string step, int err, std::string why) {
    return {std::move(step), false, err, std::move(why)};
}

constexpr std::size_t kPage = 4096;       // touching every 4 KiB maps every page of any larger page size too
constexpr std::size_t kStackMargin = 64 * 1024;  // left for the frames below us and signal delivery

// Kept out of line so the alloca'd region is this frame's, released on return.
__attribute__((noinline)) void touch_stack(std::size_t bytes) {
    auto* p = static_cast<volatile unsigned char*>(alloca(bytes));
    for (std::size_t i = 0; i < bytes; i += kPage) p[i] = 0;
    p[bytes - 1] = 0;
}

}  // namespace

std::vector<int> parse_cpu_list(std::string_view text) {
    std::vector<int> out;
    std::size_t pos = 0;
    while (pos < text.size()) {
        std::size_t end = text.find(',', pos);
        if (end == std::string_view::npos) end = text.size();
        std::string_view part = text.substr(pos, end - pos);
        while (!part.empty() && (part.back() == '\n' || part.back() == ' ')) part.remove_suffix(1);
        while (!part.empty() && part.front() == ' ') part.remove_prefix(1);
        int a = 0, b = 0;
        const auto dash = part.find('-');
        const auto first = part.substr(0, dash);
        if (std::from_chars(first.data(), first.data() + first.size(), a).ec == std::errc{} && a >= 0) {
            b = a;
            if (dash != std::string_view::npos) {
                const auto second = part.substr(dash + 1);
                if (std::from_chars(second.data(), second.data() + second.size(), b).ec != std::errc{}) b = -1;
            }
            for (int c = a; c <= b && c < CPU_SETSIZE; ++c) out.push_back(c);
        }
        pos = end + 1;
    }
    return out;
}

std::string diagnose_mlockall(int err) {
    std::string s = "mlockall(MCL_CURRENT|MCL_FUTURE) failed: " + errno_label(err) + ". ";
    switch (err) {
        case ENOMEM:
        case EPERM:
            s += "The process lacks CAP_IPC_LOCK and its RLIMIT_MEMLOCK (" + rlimit_text(RLIMIT_MEMLOCK) +
                 ") is smaller than its memory. Fix: set LimitMEMLOCK=infinity in the systemd unit (suspd.service "
                 "has it); from a shell, `prlimit --memlock=unlimited` or a `memlock unlimited` line in "
                 "/etc/security/limits.d/.";
            break;
        case EAGAIN:
            s += "Some of the memory could not be locked (a transient shortage or a locked-memory "
                 "cgroup limit); retry, or check memory.max of the service's cgroup. The unit needs "
                 "LimitMEMLOCK=infinity as well (RLIMIT_MEMLOCK: " + rlimit_text(RLIMIT_MEMLOCK) + ").";
            break;
        default:
            s += "Unexpected error. The unit needs LimitMEMLOCK=infinity (RLIMIT_MEMLOCK: " +
                 rlimit_text(RLIMIT_MEMLOCK) + ").";
            break;
    }
    return s;
}

std::string diagnose_sched(int err, int priority) {
    std::string s = "pthread_setschedparam(SCHED_FIFO, priority " + std::to_string(priority) +
                    ") failed: " + errno_label(err) + ". ";
    switch (err) {
        case EPERM:
            s += "The process has neither CAP_SYS_NICE nor an RLIMIT_RTPRIO >= " + std::to_string(priority) +
                 " (RLIMIT_RTPRIO: " + rlimit_text(RLIMIT_RTPRIO) +
                 "). Fix: set LimitRTPRIO=" + std::to_string(priority) +
                 " (or higher) in the systemd unit (CAP_SYS_NICE would lift the ceiling, which is why "
                 "suspd.service's bounding set leaves it out), and make sure the unit does not set "
                 "RestrictRealtime=yes; from a shell, an `rtprio " +
                 std::to_string(priority) +
                 "` line in /etc/security/limits.d/. With CONFIG_RT_GROUP_SCHED the service's cgroup "
                 "also needs cpu.rt_runtime_us > 0.";
            break;
        case EINVAL:
            s += "The priority is outside SCHED_FIFO's range " + std::to_string(::sched_get_priority_min(SCHED_FIFO)) +
                 ".." + std::to_string(::sched_get_priority_max(SCHED_FIFO)) + "; fix the configured priority.";
            break;
        default: s += "Unexpected error."; break;
    }
    return s;
}

std::string diagnose_affinity(int err, const std::vector<int>& cpus) {
    std::string s = "pthread_setaffinity_np(CPUs " + cpu_list_text(cpus) + ") failed: " + errno_label(err) + ". ";
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    std::vector<int> allowed_list;
    if (::sched_getaffinity(0, sizeof allowed, &allowed) == 0)
        for (int c = 0; c < CPU_SETSIZE; ++c)
            if (CPU_ISSET(c, &allowed)) allowed_list.push_back(c);
    switch (err) {
        case EINVAL:
            s += "None of these CPUs exists, is online and is allowed to this process (allowed: " +
                 cpu_list_text(allowed_list) + ", online: " + read_first_line("/sys/devices/system/cpu/online") +
                 "). Fix the configured CPU, or widen the allowed set (systemd CPUAffinity= / AllowedCPUs=, "
                 "the cgroup's cpuset.cpus, or the parent's taskset).";
            break;
        case EPERM:
            s += "Not permitted to change this thread's affinity (CAP_SYS_NICE needed for another "
                 "user's thread).";
            break;
        default: s += "Unexpected error."; break;
    }
    s += " For a dedicated core, boot with isolcpus=N nohz_full=N rcu_nocbs=N and pin the loop to N.";
    return s;
}

RtStepResult lock_memory() {
    if (::mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
        const int err = errno;
        return failed_step("mlockall", err, diagnose_mlockall(err));
    }
    return ok_step("mlockall", "all current and future pages locked");
}

RtStepResult prefault_stack(std::size_t kib) {
    const std::size_t bytes = kib * 1024;
    if (bytes == 0) return ok_step("prefault_stack", "skipped (0 KiB)");
    pthread_attr_t attr;
    if (const int rc = ::pthread_getattr_np(::pthread_self(), &attr); rc != 0)
        return failed_step("prefault_stack", rc, "pthread_getattr_np failed: " + errno_label(rc));
    void* base = nullptr;
    std::size_t size = 0;
    const int rc = ::pthread_attr_getstack(&attr, &base, &size);
    ::pthread_attr_destroy(&attr);
    if (rc != 0) return failed_step("prefault_stack", rc, "pthread_attr_getstack failed: " + errno_label(rc));
    // The stack grows down from base + size; what is left lies between here and base.
    const unsigned char here = 0;
    const auto left = static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(&here) -
                                                reinterpret_cast<std::uintptr_t>(base));
    if (bytes + kStackMargin > left)
        return failed_step("prefault_stack", ENOMEM,
                           "prefault_stack: " + std::to_string(kib) + " KiB requested but only " +
                               std::to_string(left / 1024) + " KiB of this thread's " + std::to_string(size / 1024) +
                               " KiB stack is left (minus a " + std::to_string(kStackMargin / 1024) +
                               " KiB margin). Fix: prefault less, or start the loop thread with a larger stack "
                               "(pthread_attr_setstacksize; for the main thread, LimitSTACK= / ulimit -s).");
    touch_stack(bytes);
    return ok_step("prefault_stack", std::to_string(kib) + " KiB of a " + std::to_string(size / 1024) +
                                         " KiB stack touched");
}

RtStepResult reserve_heap(std::size_t kib) {
    // mallopt returns 1 on success, 0 on error (and does not set errno).
    if (::mallopt(M_TRIM_THRESHOLD, -1) != 1)
        return failed_step("reserve_heap", 0, "mallopt(M_TRIM_THRESHOLD, -1) failed: freed heap may be returned "
                                              "to the kernel and faulted in again later");
    if (::mallopt(M_MMAP_MAX, 0) != 1)
        return failed_step("reserve_heap", 0, "mallopt(M_MMAP_MAX, 0) failed: large allocations may come from "
                                              "fresh mmap()s that fault on first touch");
    const std::size_t bytes = kib * 1024;
    if (bytes == 0) return ok_step("reserve_heap", "trimming and mmap allocation disabled; nothing reserved");
    auto* p = static_cast<volatile unsigned char*>(std::malloc(bytes));
    if (p == nullptr)
        return failed_step("reserve_heap", ENOMEM,
                           "malloc(" + std::to_string(kib) + " KiB) failed: " + errno_label(ENOMEM) +
                               ". With mlockall active this is usually RLIMIT_MEMLOCK (" +
                               rlimit_text(RLIMIT_MEMLOCK) + "): set LimitMEMLOCK=infinity, or reserve less.");
    for (std::size_t i = 0; i < bytes; i += kPage) p[i] = 0;
    std::free(const_cast<unsigned char*>(p));  // stays in the (untrimmed) heap for later allocations
    return ok_step("reserve_heap", std::to_string(kib) +
                                       " KiB touched and kept in the heap (main arena); trimming and mmap "
                                       "allocation disabled");
}

RtStepResult set_fifo_priority(int priority) {
    const int lo = ::sched_get_priority_min(SCHED_FIFO), hi = ::sched_get_priority_max(SCHED_FIFO);
    if (priority < lo || priority > hi) return failed_step("sched_fifo", EINVAL, diagnose_sched(EINVAL, priority));
    sched_param sp{};
    sp.sched_priority = priority;
    // pthread_setschedparam returns the error number instead of setting errno.
    if (const int rc = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &sp); rc != 0)
        return failed_step("sched_fifo", rc, diagnose_sched(rc, priority));
    return ok_step("sched_fifo", "SCHED_FIFO priority " + std::to_string(priority));
}

RtStepResult set_cpu_affinity(const std::vector<int>& cpus) {
    if (cpus.empty()) return ok_step("affinity", "not pinned (no CPUs configured)");
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int c : cpus) {
        if (c < 0 || c >= CPU_SETSIZE) return failed_step("affinity", EINVAL, diagnose_affinity(EINVAL, cpus));
        CPU_SET(c, &set);
    }
    if (const int rc = ::pthread_setaffinity_np(::pthread_self(), sizeof set, &set); rc != 0)
        return failed_step("affinity", rc, diagnose_affinity(rc, cpus));
    std::string detail = "pinned to CPUs " + cpu_list_text(cpus);
    const auto isolated = parse_cpu_list(read_first_line("/sys/devices/system/cpu/isolated"));
    std::vector<int> shared;
    for (int c : cpus)
        if (std::find(isolated.begin(), isolated.end(), c) == isolated.end()) shared.push_back(c);
    if (!shared.empty())
        detail += "; CPUs " + cpu_list_text(shared) +
                  " not isolated (isolcpus=): other tasks and interrupts may run there";
    return ok_step("affinity", detail);
}

RtStepResult check_preempt_rt() {
    const bool flag = read_first_line("/sys/kernel/realtime") == "1";
    utsname u{};
    const std::string version = ::uname(&u) == 0 ? std::string(u.release) + " " + u.version : std::string("?");
    if (flag || version.find("PREEMPT_RT") != std::string::npos)
        return ok_step("preempt_rt", "PREEMPT_RT kernel " + version);
    return failed_step("preempt_rt", 0,
                       "not a PREEMPT_RT kernel (/sys/kernel/realtime is not 1; kernel " + version +
                           "): wake-up latency can reach milliseconds under load. Fix: boot a PREEMPT_RT "
                           "kernel (Debian: linux-image-rt-amd64).");
}

bool RtReport::all_ok() const noexcept {
    return std::all_of(steps.begin(), steps.end(), [](const RtStepResult& s) { return s.ok; });
}

std::vector<const RtStepResult*> RtReport::failures() const {
    std::vector<const RtStepResult*> out;
    for (const auto& s : steps)
        if (!s.ok) out.push_back(&s);
    return out;
}

std::string RtReport::summary() const {
    std::string s;
    for (const auto& st : steps) s += (st.ok ? "ok   " : "FAIL ") + st.step + ": " + st.detail + "\n";
    return s;
}

RtReport apply_rt_setup(const RtOptions& opts) {
    RtReport r;
    // Lock first: with MCL_FUTURE the heap and stack pages touched next are locked as they fault in.
    if (opts.lock_memory) r.steps.push_back(lock_memory());
    if (opts.heap_reserve_kib > 0) r.steps.push_back(reserve_heap(opts.heap_reserve_kib));
    if (opts.stack_prefault_kib > 0) r.steps.push_back(prefault_stack(opts.stack_prefault_kib));
    if (!opts.cpus.empty()) r.steps.push_back(set_cpu_affinity(opts.cpus));
    if (opts.fifo_priority > 0) r.steps.push_back(set_fifo_priority(opts.fifo_priority));
    if (opts.check_preempt_rt) r.steps.push_back(check_preempt_rt());
    return r;
}

}  // namespace suspd::daemon
