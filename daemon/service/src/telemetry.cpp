#include "suspd/service/telemetry.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

namespace suspd::daemon {
namespace {

std::size_t queue_size(const TelemetryOptions& o) {
    const double one_s = std::isfinite(o.rate_hz) && o.rate_hz > 0.0 ? std::ceil(o.rate_hz) : 1.0;
    const double asked = o.queue_ticks == 0 ? 2.0 * one_s : static_cast<double>(o.queue_ticks);
    return static_cast<std::size_t>(asked < one_s ? one_s : asked);
}

// Long enough not to spin, short against the frame period (50 ms at 20 Hz).
constexpr auto kNap = std::chrono::milliseconds(5);

}  // namespace

Telemetry::Telemetry(const TelemetryOptions& opt, TelemetryHub& hub)
    : hub_(hub), encoder_(opt), queue_(queue_size(opt)) {
    if (!encoder_.warning().empty()) spdlog::warn("telemetry: {}", encoder_.warning());
}

Telemetry::~Telemetry() { stop(); }

void Telemetry::start() {
    if (running()) return;
    stop_.store(false, std::memory_order_relaxed);
    thread_ = std::thread([this] { run(); });
}

void Telemetry::stop() noexcept {
    if (!thread_.joinable()) return;
    stop_.store(true, std::memory_order_release);
    thread_.join();
}

void Telemetry::drain() {
    std::vector<std::string> lines;
    TickRecord r;
    // The lines are numbered as the hub will number them: it has this one publisher.
    encoder_.set_next_seq(hub_.last_seq() + 1);
    while (queue_.try_pop(r)) {
        encoder_.add(r, drops(), lines);
        if (lines.size() >= 16) {  // publish as we go on a long backlog
            for (std::string& l : lines) hub_.publish(std::move(l));
            lines.clear();
        }
    }
    for (std::string& l : lines) hub_.publish(std::move(l));
}

void Telemetry::run() noexcept {
    for (;;) {
        const bool last = stop_.load(std::memory_order_acquire);
        try {
            drain();
        } catch (const std::exception& e) {  // only allocation can get here: lose lines, keep going
            spdlog::error("telemetry: {}", e.what());
        }
        if (last) return;
        std::this_thread::sleep_for(kNap);
    }
}

}  // namespace suspd::daemon
