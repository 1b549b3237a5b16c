// Signals blocked before threads start, inherited by threads, read from a signalfd.
#include <catch2/catch.hpp>

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <string>
#include <thread>

#include "suspd/service/signals.hpp"

using namespace suspd::daemon;

namespace {
bool blocked_here(int signo) {
    sigset_t cur;
    pthread_sigmask(SIG_BLOCK, nullptr, &cur);
    return sigismember(&cur, signo) == 1;
}
}  // namespace

TEST_CASE("the daemon's signals are blocked, inherited by new threads, SIGPIPE ignored", "[signals]") {
    std::string err;
    REQUIRE(block_daemon_signals(&err));
    for (int s : {SIGTERM, SIGINT, SIGHUP, SIGQUIT}) REQUIRE(blocked_here(s));
    struct sigaction sa {};
    REQUIRE(sigaction(SIGPIPE, nullptr, &sa) == 0);
    REQUIRE(sa.sa_handler == SIG_IGN);

    bool thread_blocked = false;
    std::thread t([&] { thread_blocked = blocked_here(SIGTERM) && blocked_here(SIGINT); });
    t.join();
    REQUIRE(thread_blocked);  // a thread created afterwards starts with the same mask
}

TEST_CASE("a SignalFd reads the blocked signals synchronously", "[signals]") {
    REQUIRE(block_daemon_signals());
    SignalFd sfd;
    std::string err;
    REQUIRE(sfd.open(&err));
    REQUIRE(sfd.fd() >= 0);
    REQUIRE_FALSE(sfd.read().has_value());  // nothing pending: non-blocking read says so

    REQUIRE(::kill(::getpid(), SIGTERM) == 0);  // blocked, so it stays pending for the fd
    const auto got = sfd.read();
    REQUIRE(got.has_value());
    REQUIRE(got->signo == SIGTERM);
    REQUIRE(got->sender_pid == ::getpid());
    REQUIRE(std::string(signal_name(got->signo)) == "SIGTERM");

    REQUIRE(::kill(::getpid(), SIGHUP) == 0);
    REQUIRE(sfd.read()->signo == SIGHUP);
    REQUIRE_FALSE(sfd.read().has_value());

    SignalFd moved(std::move(sfd));
    REQUIRE(sfd.fd() == -1);
    REQUIRE(moved.fd() >= 0);
}
