// Where the live telemetry's lines wait for the control socket's subscribers: the last
// 256 lines in a ring, each numbered (seq, from 1) in the order they were published.
// One thread publishes (the telemetry's); readers (the socket's server thread) poll
// wake_fd() and ask for what came after the last seq they took.
//
// \note Not real-time: it locks and allocates. The loop never touches it; only the
// telemetry and socket threads do.
#pragma once
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace suspd::daemon {

// What a subscriber is told when it subscribes.
struct TelemetryStreamInfo {
    double rate_hz = 0.0;
    double points_hz = 0.0;
    double frame_hz = 0.0;
};

class TelemetryHub {
public:
    static constexpr std::size_t kRingLines = 256;

    explicit TelemetryHub(TelemetryStreamInfo info = {});  // throws std::runtime_error (eventfd)
    ~TelemetryHub();
    TelemetryHub(const TelemetryHub&) = delete;
    TelemetryHub& operator=(const TelemetryHub&) = delete;

    // Appends one line (without '\n'), numbered last_seq() + 1, dropping the oldest beyond
    // the ring, and makes wake_fd() readable. Returns its seq.
    std::uint64_t publish(std::string line);

    // Lines after `seq`, oldest first, into `out` (cleared). When some of them have left the
    // ring already, `missed` says how many (0 otherwise). Returns the seq of the last line
    // given (`seq` when there was none newer).
    using Line = std::shared_ptr<const std::string>;
    std::uint64_t since(std::uint64_t seq, std::vector<Line>& out, std::uint64_t& missed) const;
    // The same as text: a {"kind":"gap","lines":N} line first when some were missed.
    std::uint64_t lines_since(std::uint64_t seq, std::vector<std::string>& out) const;

    std::uint64_t last_seq() const;
    // Readable after a publish until drained (drain_wake()); for poll().
    int wake_fd() const noexcept { return wake_fd_; }
    void drain_wake() const noexcept;
    const TelemetryStreamInfo& info() const noexcept { return info_; }

private:
    TelemetryStreamInfo info_;
    int wake_fd_ = -1;
    mutable std::mutex m_;
    std::deque<Line> ring_;  // ring_.back() has seq_
    std::uint64_t seq_ = 0;
};

// {"kind":"gap","lines":N}: N lines this reader did not get.
std::string gap_line(std::uint64_t lines);

}  // namespace suspd::daemon
