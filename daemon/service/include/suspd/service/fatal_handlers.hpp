// The last line of defence: when the process dies of a fatal signal (SIGSEGV, SIGBUS,
// SIGFPE, SIGILL, SIGABRT — the watchdog's abort among them) or std::terminate, the valve
// is written to its safe voltage with one async-signal-safe call before the process goes
// on to die as it would have (the signal is re-raised with its default action, so systemd
// and core dumps see the real cause). Under systemd ExecStopPost= writes it again.
#pragma once
#include "suspd/drivers/daq.hpp"

namespace suspd::daemon {

// Installs the handlers (idempotent) and makes `daq` the device they make safe; nullptr
// disarms them. \note The Daq's safe() must be async-signal-safe (every backend's is:
// one ioctl on the card, plain stores on the simulated bench).
void arm_fatal_handlers(drivers::Daq* daq) noexcept;

}  // namespace suspd::daemon
