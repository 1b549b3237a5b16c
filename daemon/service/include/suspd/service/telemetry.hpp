// The live telemetry: a second sink for the loop's records (behind a TickTee, next to the
// recorder) with its own lock-free queue and thread. The thread turns the records into
// frame and stats lines (telemetry_encoder.hpp) and publishes them into a TelemetryHub,
// from which the control socket streams them to its subscribers. The loop only ever
// try_push()es; a full queue costs the telemetry a record (counted), never the loop a wait.
#pragma once
#include <atomic>
#include <cstdint>
#include <thread>

#include "suspd/realtime/spsc_queue.hpp"
#include "suspd/realtime/tick_sink.hpp"
#include "suspd/service/telemetry_encoder.hpp"
#include "suspd/service/telemetry_hub.hpp"

namespace suspd::daemon {

class Telemetry final : public TickSink {
public:
    // Allocates the queue (opt.queue_ticks, at least 1 s of ticks). `hub` outlives this.
    // Throws std::invalid_argument for bad rates (TelemetryEncoder).
    Telemetry(const TelemetryOptions& opt, TelemetryHub& hub);
    ~Telemetry() override;  // stop()
    Telemetry(const Telemetry&) = delete;
    Telemetry& operator=(const Telemetry&) = delete;

    // \note Real-time: wait-free, no allocation, no lock. The loop's thread only.
    bool push(const TickRecord& r) noexcept override {
        if (queue_.try_push(r)) return true;
        dropped_.fetch_add(1, std::memory_order_relaxed);
        return false;
    }
    std::uint64_t drops() const noexcept override { return dropped_.load(std::memory_order_relaxed); }

    // Starts the thread (throws std::system_error). stop(): it drains what is queued,
    // publishes it and ends. Idempotent.
    void start();
    void stop() noexcept;
    bool running() const noexcept { return thread_.joinable(); }

    const TelemetryEncoder& encoder() const noexcept { return encoder_; }  // stopped only
    std::size_t queue_capacity() const noexcept { return queue_.capacity(); }
    static TelemetryStreamInfo stream_info(const TelemetryOptions& opt) noexcept {
        return {opt.rate_hz, opt.points_hz, opt.frame_hz};
    }

private:
    void run() noexcept;
    void drain();

    TelemetryHub& hub_;
    TelemetryEncoder encoder_;
    SpscQueue<TickRecord> queue_;
    std::atomic<std::uint64_t> dropped_{0};
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

}  // namespace suspd::daemon
