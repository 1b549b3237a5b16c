// RT set-up: diagnoses name the call, the errno and the fix; the steps that need no
// privilege work; refused parameters are refused before any system call.
#include <catch2/catch.hpp>

#include <cerrno>
#include <string>

#include "suspd/realtime/rt_setup.hpp"

using namespace suspd::daemon;

namespace {
bool has(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }
}  // namespace

TEST_CASE("parse_cpu_list reads the kernel's CPU list format", "[rt_setup]") {
    REQUIRE(parse_cpu_list("0-2,5\n") == std::vector<int>{0, 1, 2, 5});
    REQUIRE(parse_cpu_list("3") == std::vector<int>{3});
    REQUIRE(parse_cpu_list("").empty());
    REQUIRE(parse_cpu_list("x,7").size() == 1);
}

TEST_CASE("diagnoses say which call failed, with which errno, and how to fix it", "[rt_setup]") {
    const std::string m = diagnose_mlockall(ENOMEM);
    CHECK(has(m, "mlockall(MCL_CURRENT|MCL_FUTURE)"));
    CHECK(has(m, "ENOMEM"));
    CHECK(has(m, "RLIMIT_MEMLOCK"));
    CHECK(has(m, "LimitMEMLOCK=infinity"));
    CHECK(has(m, "CAP_IPC_LOCK"));

    const std::string s = diagnose_sched(EPERM, 80);
    CHECK(has(s, "pthread_setschedparam(SCHED_FIFO, priority 80)"));
    CHECK(has(s, "EPERM"));
    CHECK(has(s, "CAP_SYS_NICE"));
    CHECK(has(s, "LimitRTPRIO=80"));
    CHECK(has(s, "RLIMIT_RTPRIO"));
    CHECK(has(s, "RestrictRealtime"));

    const std::string a = diagnose_affinity(EINVAL, {3});
    CHECK(has(a, "pthread_setaffinity_np(CPUs 3)"));
    CHECK(has(a, "EINVAL"));
    CHECK(has(a, "isolcpus="));
}

TEST_CASE("an out-of-range FIFO priority or CPU is refused with a diagnosis", "[rt_setup]") {
    const RtStepResult p = set_fifo_priority(0);  // SCHED_FIFO priorities are 1..99
    REQUIRE_FALSE(p.ok);
    REQUIRE(p.err == EINVAL);
    REQUIRE(p.step == "sched_fifo");
    REQUIRE(has(p.detail, "1..99"));

    const RtStepResult c = set_cpu_affinity({-1});
    REQUIRE_FALSE(c.ok);
    REQUIRE(c.err == EINVAL);
    REQUIRE(has(c.detail, "pthread_setaffinity_np"));

    REQUIRE(set_cpu_affinity({}).ok);  // nothing configured: nothing to do
}

TEST_CASE("the stack is prefaulted within the thread's stack, and refused beyond it", "[rt_setup]") {
    const RtStepResult ok = prefault_stack(128);
    REQUIRE(ok.ok);
    REQUIRE(ok.step == "prefault_stack");
    const RtStepResult too_big = prefault_stack(std::size_t{1} << 30);  // 1 TiB
    REQUIRE_FALSE(too_big.ok);
    REQUIRE(too_big.err == ENOMEM);
    REQUIRE(has(too_big.detail, "stack"));
}

TEST_CASE("apply_rt_setup runs the enabled steps and reports each", "[rt_setup]") {
    RtOptions o;
    o.lock_memory = false;   // would lock the test process: covered by the VM tests
    o.fifo_priority = 0;     // leave the policy alone
    o.heap_reserve_kib = 1024;
    o.stack_prefault_kib = 64;
    o.check_preempt_rt = true;
    const RtReport r = apply_rt_setup(o);
    REQUIRE(r.steps.size() == 3);  // reserve_heap, prefault_stack, preempt_rt
    REQUIRE(r.steps[0].step == "reserve_heap");
    REQUIRE(r.steps[0].ok);
    REQUIRE(r.steps[1].step == "prefault_stack");
    REQUIRE(r.steps[1].ok);
    REQUIRE(r.steps[2].step == "preempt_rt");  // either answer is right; it must explain itself
    REQUIRE_FALSE(r.steps[2].detail.empty());
    REQUIRE(r.all_ok() == r.steps[2].ok);
    REQUIRE(r.failures().size() == (r.steps[2].ok ? 0u : 1u));
    REQUIRE(r.summary().rfind("ok   reserve_heap: ", 0) == 0);
}
