// The recorder: the loop hands it ticks and events without waiting; its own (ordinary,
// non-real-time) thread drains them into a RecordingWriter in blocks.
//
// The loop calls push() on every tick whether or not a recording is running; start()
// and stop() (e.g. `record start FILE` / `record stop` on the control socket) switch
// recording on and off under it without the loop noticing. Everything push() accepted
// before stop() returns is in the file when stop() returns - unless the disk refused it:
// a failed block write is rolled back (the file keeps only complete blocks), counted in
// health(), noted as Note events in the recording itself (when the failure starts - best
// effort, the disk may refuse that too - and with what it cost when blocks land again),
// and the recorder goes on with the next block.
#pragma once
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>

#include "suspd/recording/recording.hpp"
#include "suspd/realtime/spsc_queue.hpp"
#include "suspd/realtime/tick_record.hpp"
#include "suspd/realtime/tick_sink.hpp"

namespace suspd::daemon {

// What a finished recording holds (stop()'s answer; worth logging and telling the client).
struct RecordingSummary {
    std::string path;
    std::uint64_t ticks = 0, events = 0, blocks = 0;  // written, in complete blocks
    std::uint64_t tick_drops = 0, event_drops = 0;    // refused by a full queue
    bool ok = true;                                   // false if any write failed
    std::string error;                                // the first write error
    std::uint64_t write_errors = 0;                   // failed block writes (see RecorderHealth)
    std::uint64_t lost_blocks = 0, lost_ticks = 0, lost_events = 0;
};

// How the recording's disk is doing, for status. Counts are of the current (or last)
// recording and reset by start().
struct RecorderHealth {
    std::uint64_t write_errors = 0;   // block writes that failed (each rolled back)
    std::uint64_t lost_blocks = 0;    // the blocks they were: not in the file
    std::uint64_t lost_ticks = 0, lost_events = 0;  // the records those blocks held
    bool failing = false;             // the latest block write failed (not recovered yet)
    std::uint64_t syncs = 0;          // fdatasync(2)s done
    std::uint64_t sync_errors = 0;
    bool last_sync_ok = true;         // the latest fdatasync succeeded (true before the first)
    std::string first_error;          // the first write or sync error ("" when none)
    std::string last_error;           // the latest
};

class Recorder final : public TickSink {
public:
    struct Options {
        std::size_t tick_capacity = 1u << 14;  // queued ticks: 16 s at 1 kHz of writer stall
        std::size_t event_capacity = 256;
        std::size_t block_ticks = 256;
        std::size_t block_events = 32;
        std::chrono::milliseconds idle_sleep{5};        // writer's nap when both queues are empty
        std::chrono::milliseconds flush_interval{250};  // a partial block reaches the file at most this late
        // While data arrives, the pending blocks are written and fdatasync(2)ed at least this
        // often, so a power loss costs at most about this much. 0: only at stop().
        std::chrono::milliseconds sync_interval{1000};
        // Test seam: the writer thread starts held (pops nothing) until release_writer()
        // or stop(), so a test can fill the queue deterministically.
        bool hold_writer = false;
        // Test seams: the writer thread's clock for flush_interval and sync_interval (empty:
        // std::chrono::steady_clock::now; called only on the writer thread), and the
        // writer's system calls (see WriterIo).
        std::function<std::chrono::steady_clock::time_point()> clock;
        WriterIo io;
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
    bool push(const TickRecord& r) noexcept override;
    // Same for an event (gain change, state change, fault, note). One producer thread.
    // \note Real-time: wait-free, no allocation, no lock.
    bool push_event(const EventRecord& e) noexcept;

    std::uint64_t drops() const noexcept override { return tick_drops_.load(std::memory_order_relaxed); }
    std::uint64_t event_drops() const noexcept { return event_drops_.load(std::memory_order_relaxed); }
    std::uint64_t records_written() const noexcept { return ticks_written_.load(std::memory_order_relaxed); }
    std::uint64_t events_written() const noexcept { return events_written_.load(std::memory_order_relaxed); }
    std::size_t queued_approx() const noexcept { return ticks_.size_approx(); }
    std::string last_error() const;  // the first error of the current (or last) recording
    std::string path() const;
    // The disk's side: failed writes, what they lost, syncs. Any thread.
    // \note This method is not real-time safe (it copies strings under a lock).
    RecorderHealth health() const;
    std::uint64_t lost_ticks() const noexcept { return lost_ticks_.load(std::memory_order_relaxed); }
    std::uint64_t write_errors() const noexcept { return write_errors_.load(std::memory_order_relaxed); }

    void release_writer() noexcept { held_.store(false, std::memory_order_release); }

private:
    struct Timers;  // the writer thread's flush and sync times (recorder.cpp)
    // A run of failed block writes, from the first failure to the next block that lands.
    struct Outage {
        bool active = false;
        std::uint64_t errors = 0, blocks = 0, ticks = 0, events = 0;  // the writer's counts before it
        std::string cause;
    };

    void run();
    std::size_t drain(Timers& tm);
    void timed_work(Timers& tm);
    void watch_writer();
    void note_write_event(const char* what);
    void publish_health(bool force);
    void check(bool ok);
    void note_error(const std::string& e);

    Options opts_;
    SpscQueue<TickRecord> ticks_;
    SpscQueue<EventRecord> events_;
    RecordingWriter writer_;  // the writer thread's alone while it runs; start/stop's otherwise
    std::uint64_t last_tick_ = 0;  // last tick written, likewise
    Outage outage_;                // likewise
    std::uint64_t published_[4] = {};  // likewise: what publish_health() last copied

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
    std::atomic<std::uint64_t> lost_ticks_{0}, write_errors_{0};

    std::mutex control_mutex_;        // start() and stop() against each other
    mutable std::mutex state_mutex_;  // path_, error_, health_ (the writer thread updates them)
    std::string path_, error_;
    RecorderHealth health_;
    std::thread worker_;
};

}  // namespace suspd::daemon
