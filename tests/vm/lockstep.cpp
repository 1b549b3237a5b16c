#include "lockstep.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>

namespace suspd::vmtest {
namespace {

long long mono_ns() noexcept {
    timespec t{};
    clock_gettime(CLOCK_MONOTONIC, &t);
    return static_cast<long long>(t.tv_sec) * 1000000000LL + t.tv_nsec;
}

void sleep_until(long long ns) noexcept {
    const timespec t{static_cast<time_t>(ns / 1000000000LL), static_cast<long>(ns % 1000000000LL)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, nullptr) == EINTR) {
    }
}

}  // namespace

Lockstep::Lockstep(long long period_ns, long long poll_ns) noexcept
    : period_(period_ns > 0 ? period_ns : 1), poll_(poll_ns > 0 ? poll_ns : 1) {}

void Lockstep::start(long long now_ns, lsampl_t code) noexcept {
    // As if the controller had written half a period ago: the next fallback is one period on.
    expect_ = now_ns - period_ / 2;
    last_ = code;
}

bool Lockstep::wait(BenchIo& io, lsampl_t& code) noexcept {
    const long long t0 = mono_ns();
    long long t = t0;
    lsampl_t c = last_;
    for (;;) {
        if (!io.read_valve_code(c)) return false;
        ++st_.polls;
        t = mono_ns();
        if (c != last_) {  // the controller's new command: this period applies it
            expect_ = t;
            ++st_.triggered;
            break;
        }
        // Half a period after the write was due: the controller repeated its code or missed
        // the tick. Go on with the held command; after a long stall, no burst of periods.
        const long long fallback = expect_ + period_ + period_ / 2;
        if (t >= fallback) {
            expect_ = std::max(expect_ + period_, t - period_ / 2);
            ++st_.fallbacks;
            break;
        }
        sleep_until(std::min(t + poll_, fallback));
    }
    last_ = c;
    code = c;
    st_.max_wait_us = std::max(st_.max_wait_us, static_cast<double>(t - t0) * 1.0e-3);
    return true;
}

}  // namespace suspd::vmtest
