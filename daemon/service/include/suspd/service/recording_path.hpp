// Where a socket `record start NAME` may write: only inside recording.dir. Any operator
// in the socket's group may ask, and the daemon's own files (its state, the config it
// may write to) must not be reachable that way. `suspd run --record FILE` is the admin's
// choice and does not pass through here.
#pragma once
#include <ctime>
#include <string>

namespace suspd::daemon {

struct RecordingPath {
    std::string path;   // the file to create, when error is empty
    std::string error;  // why the name is refused, naming the recording directory
    bool ok() const noexcept { return error.empty(); }
};

// A relative NAME goes under `dir`; an absolute one must lie inside it. Refused: an empty
// name, a name ending in a directory, any `..` component (with symbolic links `a/..` need
// not be `.`, so none is normalised away), a path outside `dir`, and a parent directory
// that resolves (through symbolic links) outside it. Missing subdirectories below `dir`
// are created (0750); `dir` itself must exist. The file itself is created later with
// O_EXCL, which refuses an existing file or a symbolic link in its place.
// \note Not real-time: it touches the file system.
RecordingPath recording_path(const std::string& dir, const std::string& name);

// The recording an experiment makes for itself: `<experiment>-<YYYYmmddTHHMMSSZ>.suspd` (UTC),
// the name reduced to letters, digits, '.', '-' and '_' (others become '_'; a leading '.'
// too, so it is never hidden, and never empty), so it is one plain file name. An `attempt`
// above 1 (the name was taken: two experiments in one second) is appended: `...Z-2.suspd`.
std::string experiment_recording_name(const std::string& experiment, std::time_t when, int attempt = 1);

}  // namespace suspd::daemon
