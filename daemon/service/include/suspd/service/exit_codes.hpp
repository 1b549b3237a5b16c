// Exit codes of suspd's commands (README): 0 success, 2 bad input (config, arguments,
// device), 3 the run failed (plant, loop, recording).
#pragma once

namespace suspd::daemon {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitRunFailed = 3;

}  // namespace suspd::daemon
