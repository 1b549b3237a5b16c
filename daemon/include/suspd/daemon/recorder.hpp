// The recorder: the loop hands it ticks and events without waiting; its own (ordinary,
// non-real-time) thread drains them into a RecordingWriter in blocks.
//
// The loop calls push() on every tick whether or not a recording is running; start()
// and stop() (e.g. `record start FILE` / `record stop` on the control socket) switch
// recording on and off under it without the loop noticing. Everything push() accepted
// before stop() returns is in the file when stop() returns.
#pragma once
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>

#include "suspd/daemon/recording.hpp"
#include "suspd/daemon/spsc_queue.hpp"
#include "suspd/daemon/tick_record.hpp"

namespace suspd::daemon {

// What a finished recording holds (stop()'s answer; worth logging and telling the client).
struct RecordingSummary {
    std::string path;
    std::uint64_t ticks = 0, events = 0, blocks = 0;  // written, in complete blocks
    std::uint64_t tick_drops = 0, event_drops = 0;    // refused by a full queue
    bool ok = true;                                   // false if any write failed
    std::string error;                                // the first write error
};

class Recorder {
public:
    struct Options {
        std::size_t tick_capacity = 1u << 14;  // queued ticks: 16 s at 1 kHz of writer stall
        std::size_t event_capacity = 256;
        std::size_t block_ticks = 256;
        std::size_t block_events = 32;
        std::chrono::milliseconds idle_sleep{5};        // writer's nap when both queues are empty
        std::chrono::milliseconds flush_interval{250};  // a partial block reaches the file at most this late
        bool sync_on_flush = false;                     // fdatasync(2) after each timed flush
        // Test seam: the writer thread starts held (pops nothing) until release_writer()
        // or stop(), so a test can fill the queue deterministically.
        bool hold_writer = false;
    };

    // Allocates both queues. \note This method is not real-time safe.
    Recorder();
    explicit Recorder(Options opts);
    ~Recorder();  // stop()
    Recorder(const Recorder&) = delete;
    Recorder& operator=(const Recorder&) = delete;

    // Opens the file, writes the header and starts the writer thread; from then on push()
    // queues. False (see last_error()) if already recording or the file cannot be created.
    // \note This method is not real-time safe. Call start/stop from one control thread.
    bool start(const std::string& path, std::string_view header_json,
               RecordingWriter::OpenMode mode = RecordingWriter::OpenMode::CreateNew);
    // Stops accepting, waits for any push() in flight, drains both queues, writes the last
    // blocks, a RecordStop event, fdatasyncs and closes. Harmless when not recording.
    // \note This method is not real-time safe (it joins the writer thread).
    RecordingSummary stop();
    bool recording() const noexcept { return accepting_.load(std::memory_order_acquire); }

    // Queues one tick. False only when the queue is full: the tick is dropped and counted.
    // When not recording the tick is not wanted, and push returns true.
    // \note Real-time: wait-free, no allocation, no lock. One producer thread (the loop).
    bool push(const TickRecord& r) noexcept;
    // Same for an event (gain change, state change, fault, note). One producer thread.
    // \note Real-time: wait-free, no allocation, no lock.
    bool push_event(const EventRecord& e) noexcept;

    std::uint64_t drops() const noexcept { return tick_drops_.load(std::memory_order_relaxed); }
    std::uint64_t event_drops() const noexcept { return event_drops_.load(std::memory_order_relaxed); }
    std::uint64_t records_written() const noexcept { return ticks_written_.load(std::memory_order_relaxed); }
    std::uint64_t events_written() const noexcept { return events_written_.load(std::memory_order_relaxed); }
    std::size_t queued_approx() const noexcept { return ticks_.size_approx(); }
    std::string last_error() const;
    std::string path() const;

    void release_writer() noexcept { held_.store(false, std::memory_order_release); }

private:
    void run();
    void note_error(const std::string& e);

    Options opts_;
    SpscQueue<TickRecord> ticks_;
    SpscQueue<EventRecord> events_;
    RecordingWriter writer_;  // the writer thread's alone while it runs; start/stop's otherwise
    std::uint64_t last_tick_ = 0;  // last tick written, likewise

    // What push() touches, on a line of its own so the writer thread's counter updates
    // never invalidate it under the loop. accepting_ gates push(); the busy flags close
    // the race with stop() (see push()).
    alignas(kCacheLine) std::atomic<bool> accepting_{false};
    std::atomic<bool> tick_busy_{false}, event_busy_{false};
    std::atomic<std::uint64_t> tick_drops_{0}, event_drops_{0};
    // The writer thread's.
    alignas(kCacheLine) std::atomic<bool> stop_requested_{false};
    std::atomic<bool> held_{false};
    std::atomic<std::uint64_t> ticks_written_{0}, events_written_{0};

    std::mutex control_mutex_;        // start() and stop() against each other
    mutable std::mutex state_mutex_;  // path_ and error_ (the writer thread notes errors)
    std::string path_, error_;
    std::thread worker_;
};

}  // namespace suspd::daemon
