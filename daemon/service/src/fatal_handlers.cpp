#include "suspd/service/fatal_handlers.hpp"

#include <signal.h>

#include <csignal>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <exception>

namespace suspd::daemon {

namespace {

std::atomic<drivers::Daq*> g_daq{nullptr};
constexpr int kFatal[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};

void say(const char* s) noexcept {
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, s, std::strlen(s));
}

// Only async-signal-safe calls from here on.
void make_safe(const char* why) noexcept {
    drivers::Daq* daq = g_daq.exchange(nullptr);  // once, even if two threads die at once
    if (daq == nullptr) return;
    say("suspd: ");
    say(why);
    say(daq->safe() == drivers::Status::Ok ? ": valve written to its safe voltage\n"
                                           : ": writing the valve's safe voltage FAILED\n");
}

void on_fatal_signal(int sig) {
    const int saved = errno;
    const char* name = sig == SIGSEGV ? "SIGSEGV" : sig == SIGBUS ? "SIGBUS" : sig == SIGFPE ? "SIGFPE"
                       : sig == SIGILL ? "SIGILL" : "SIGABRT";
    make_safe(name);
    errno = saved;
    // SA_RESETHAND restored the default action: re-raise to die of the real cause.
    ::raise(sig);
}

void on_terminate() {
    make_safe("std::terminate");
    std::signal(SIGABRT, SIG_DFL);
    std::abort();
}

}  // namespace

void arm_fatal_handlers(drivers::Daq* daq) noexcept {
    static std::atomic<bool> installed{false};
    g_daq.store(daq);
    if (daq == nullptr || installed.exchange(true)) return;
    // An alternate stack, so a stack overflow on the main thread still reaches the handler.
    static char alt[64 * 1024];
    stack_t ss{};
    ss.ss_sp = alt;
    ss.ss_size = sizeof alt;
    ::sigaltstack(&ss, nullptr);
    struct sigaction sa {};
    sa.sa_handler = on_fatal_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND | SA_ONSTACK;
    for (int s : kFatal) ::sigaction(s, &sa, nullptr);
    std::set_terminate(on_terminate);
}

}  // namespace suspd::daemon
