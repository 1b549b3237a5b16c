// Real-time process and thread set-up: memory locking, prefaulting, SCHED_FIFO, affinity.
//
// Each step returns what it did and, on failure, a diagnosis naming the call, the errno
// and how to fix it. apply_rt_setup() runs every step and reports each; whether a failure
// is fatal (real hardware) or tolerable (sim, development) is the daemon's decision.
//
// \note None of this is real-time: call it once at start-up, before the loop runs.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace suspd::daemon {

struct RtStepResult {
    std::string step;       // "mlockall", "prefault_stack", "reserve_heap", "sched_fifo", "affinity", "preempt_rt"
    bool ok = false;
    int err = 0;            // errno of the failing call (0 when ok or not an errno failure)
    std::string detail;     // what was done, when ok; the diagnosis (call, errno, fix) otherwise
};

// mlockall(MCL_CURRENT | MCL_FUTURE): no page of the process may be paged out, and later
// mappings are locked as they are made.
RtStepResult lock_memory();

// Touches `kib` KiB of the calling thread's stack, page by page, so that the pages the
// loop will use are mapped (and, after lock_memory, locked) before it runs. Call it on
// the thread that will run the loop: every thread has its own stack. Refuses a size
// that would not fit in the thread's stack.
RtStepResult prefault_stack(std::size_t kib);

// Keeps freed heap memory in the process and serves large allocations from the heap
// (mallopt M_TRIM_THRESHOLD = -1, M_MMAP_MAX = 0), then allocates, touches and frees a
// `kib` KiB block so that much heap is mapped and stays mapped.
RtStepResult reserve_heap(std::size_t kib);

// SCHED_FIFO at `priority` (1..99) for the calling thread.
RtStepResult set_fifo_priority(int priority);

// Pins the calling thread to the given CPUs (empty: leave the affinity alone, ok).
// Notes in detail when a CPU is not in /sys/devices/system/cpu/isolated.
RtStepResult set_cpu_affinity(const std::vector<int>& cpus);

// Whether the kernel is PREEMPT_RT (/sys/kernel/realtime reads 1).
RtStepResult check_preempt_rt();

// Whether the calling thread holds capability `cap` (CAP_SYS_NICE, CAP_CHOWN, ...) in its
// effective set. False when it cannot be asked.
bool has_capability(int cap) noexcept;

// The ceiling SCHED_FIFO is allowed up to without CAP_SYS_NICE: RLIMIT_RTPRIO (soft).
struct PriorityCeiling {
    bool cap_sys_nice = false;  // the ceiling does not apply
    long soft = 0, hard = 0;    // -1: unlimited
    bool raised = false;        // the soft limit was raised towards the hard one to fit
    bool allows(int priority) const noexcept { return cap_sys_nice || soft < 0 || priority <= soft; }
};
// Reads the ceiling for `priority`; when the soft limit is below it and the hard one is
// not, raises the soft one to the hard one (any process may) and says so in `raised`.
PriorityCeiling priority_ceiling(int priority) noexcept;

// The diagnoses, separate from the calls so their wording can be tested.
std::string diagnose_mlockall(int err);
std::string diagnose_sched(int err, int priority);
std::string diagnose_affinity(int err, const std::vector<int>& cpus);
// Parses a kernel CPU list ("0-2,5"); malformed parts are ignored.
std::vector<int> parse_cpu_list(std::string_view text);

struct RtOptions {
    bool lock_memory = true;
    std::size_t stack_prefault_kib = 256;  // 0: skip
    std::size_t heap_reserve_kib = 8192;   // 0: skip
    int fifo_priority = 80;                // 0: leave the scheduling policy alone
    std::vector<int> cpus;                 // empty: leave the affinity alone
    bool check_preempt_rt = true;
};

struct RtReport {
    std::vector<RtStepResult> steps;
    bool all_ok() const noexcept;
    std::vector<const RtStepResult*> failures() const;
    // One line per step: "ok   mlockall: ..." / "FAIL sched_fifo: ...".
    std::string summary() const;
};

// Runs the enabled steps in order (memory first, so the later pages are locked as they
// are touched) on the calling thread — call it from the thread that will run the loop.
// Every step is attempted even after a failure, so the report lists all that need fixing.
RtReport apply_rt_setup(const RtOptions& opts);

}  // namespace suspd::daemon
