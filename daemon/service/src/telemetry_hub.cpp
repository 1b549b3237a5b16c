#include "suspd/service/telemetry_hub.hpp"

#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>

#include "suspd/protocol/socket_util.hpp"

namespace suspd::daemon {

TelemetryHub::TelemetryHub(TelemetryStreamInfo info) : info_(info) {
    wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
    if (wake_fd_ < 0) throw std::runtime_error("telemetry: eventfd: " + errno_text(errno));
}

TelemetryHub::~TelemetryHub() { close_fd(wake_fd_); }

std::uint64_t TelemetryHub::publish(std::string line) {
    auto shared = std::make_shared<const std::string>(std::move(line));
    std::uint64_t seq = 0;
    {
        std::lock_guard lock(m_);
        ring_.push_back(std::move(shared));
        if (ring_.size() > kRingLines) ring_.pop_front();
        seq = ++seq_;
    }
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
    return seq;
}

std::uint64_t TelemetryHub::since(std::uint64_t seq, std::vector<Line>& out, std::uint64_t& missed) const {
    out.clear();
    missed = 0;
    std::lock_guard lock(m_);
    if (seq >= seq_) return seq_ > seq ? seq_ : seq;  // nothing newer (a seq from the future: none either)
    const std::uint64_t oldest = seq_ - ring_.size() + 1;  // seq of ring_.front()
    std::uint64_t from = seq + 1;
    if (from < oldest) {
        missed = oldest - from;
        from = oldest;
    }
    for (std::uint64_t s = from; s <= seq_; ++s) out.push_back(ring_[static_cast<std::size_t>(s - oldest)]);
    return seq_;
}

std::uint64_t TelemetryHub::lines_since(std::uint64_t seq, std::vector<std::string>& out) const {
    std::vector<Line> lines;
    std::uint64_t missed = 0;
    const std::uint64_t last = since(seq, lines, missed);
    out.clear();
    if (missed > 0) out.push_back(gap_line(missed));
    for (const Line& l : lines) out.push_back(*l);
    return last;
}

std::uint64_t TelemetryHub::last_seq() const {
    std::lock_guard lock(m_);
    return seq_;
}

void TelemetryHub::drain_wake() const noexcept {
    std::uint64_t n = 0;
    [[maybe_unused]] const ssize_t r = ::read(wake_fd_, &n, sizeof n);
}

std::string gap_line(std::uint64_t lines) { return "{\"kind\":\"gap\",\"lines\":" + std::to_string(lines) + "}"; }

}  // namespace suspd::daemon
