// Exit codes of suspd's commands (README): 0 success, 2 bad input (config, arguments,
// device, a file that is no recording), 3 the run failed (plant, loop, recording);
// `recording info` alone: 1 the recording is readable but damaged (torn, corrupt, gaps).
#pragma once

namespace suspd::daemon {

constexpr int kExitOk = 0;
constexpr int kExitRecordingDamaged = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitRunFailed = 3;

}  // namespace suspd::daemon
