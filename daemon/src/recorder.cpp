// The recorder's writer thread and the loop-facing push().
#include "suspd/daemon/recorder.hpp"

#include <pthread.h>
#include <sched.h>

#include <system_error>

namespace suspd::daemon {

Recorder::Recorder() : Recorder(Options{}) {}

Recorder::Recorder(Options opts)
    : opts_(opts),
      ticks_(opts.tick_capacity),
      events_(opts.event_capacity),
      writer_(opts.block_ticks, opts.block_events) {}

Recorder::~Recorder() { stop(); }

std::string Recorder::last_error() const {
    std::lock_guard lock(state_mutex_);
    return error_;
}

std::string Recorder::path() const {
    std::lock_guard lock(state_mutex_);
    return path_;
}

void Recorder::note_error(const std::string& e) {
    std::lock_guard lock(state_mutex_);
    if (error_.empty()) error_ = e;  // the first error is the informative one
}

bool Recorder::push(const TickRecord& r) noexcept {
    // Dekker-style handshake with stop(): we raise busy, then look at accepting_; stop()
    // lowers accepting_, then waits for busy to fall. With all four operations seq_cst,
    // either we see accepting_ false, or stop() sees us busy and waits: no tick can land
    // in the queue after stop() has drained it.
    tick_busy_.store(true, std::memory_order_seq_cst);
    bool ok = true;
    if (accepting_.load(std::memory_order_seq_cst)) {
        ok = ticks_.try_push(r);
        if (!ok) tick_drops_.fetch_add(1, std::memory_order_relaxed);
    }
    tick_busy_.store(false, std::memory_order_seq_cst);
    return ok;
}

bool Recorder::push_event(const EventRecord& e) noexcept {
    event_busy_.store(true, std::memory_order_seq_cst);
    bool ok = true;
    if (accepting_.load(std::memory_order_seq_cst)) {
        ok = events_.try_push(e);
        if (!ok) event_drops_.fetch_add(1, std::memory_order_relaxed);
    }
    event_busy_.store(false, std::memory_order_seq_cst);
    return ok;
}

bool Recorder::start(const std::string& path, std::string_view header_json, RecordingWriter::OpenMode mode) {
    std::lock_guard control(control_mutex_);
    if (worker_.joinable()) {
        std::lock_guard lock(state_mutex_);
        error_ = "already recording to " + path_;
        return false;
    }
    {
        std::lock_guard lock(state_mutex_);
        error_.clear();
        path_ = path;
    }
    if (!writer_.open(path, header_json, mode)) {
        note_error(writer_.error());
        return false;
    }
    // No push is in flight (accepting_ is false), so the counters can be reset plainly.
    tick_drops_.store(0);
    event_drops_.store(0);
    ticks_written_.store(0);
    events_written_.store(0);
    stop_requested_.store(false);
    last_tick_ = 0;
    held_.store(opts_.hold_writer);
    try {
        worker_ = std::thread([this] { run(); });
    } catch (const std::system_error& e) {
        note_error(std::string("cannot start the recorder thread: ") + e.what());
        writer_.close(false);
        return false;
    }
    accepting_.store(true, std::memory_order_seq_cst);
    return true;
}

RecordingSummary Recorder::stop() {
    std::lock_guard control(control_mutex_);
    RecordingSummary s;
    if (!worker_.joinable()) return s;
    accepting_.store(false, std::memory_order_seq_cst);
    // A push that saw accepting_ true may still be writing its slot: let it finish.
    while (tick_busy_.load(std::memory_order_seq_cst) || event_busy_.load(std::memory_order_seq_cst))
        std::this_thread::yield();
    held_.store(false, std::memory_order_release);
    stop_requested_.store(true, std::memory_order_release);  // after this, the queues only shrink
    worker_.join();

    // The thread has drained everything; the writer is ours again.
    s.tick_drops = tick_drops_.load();
    s.event_drops = event_drops_.load();
    const std::string stop_text = "record stop: " + std::to_string(writer_.ticks_written() + writer_.pending_ticks()) +
                                  " ticks, " + std::to_string(s.tick_drops) + " tick drops, " +
                                  std::to_string(s.event_drops) + " event drops";
    writer_.append(make_event(last_tick_, EventKind::RecordStop, stop_text));
    if (!writer_.close(true)) note_error(writer_.error());
    ticks_written_.store(writer_.ticks_written());
    events_written_.store(writer_.events_written());
    s.ticks = writer_.ticks_written();
    s.events = writer_.events_written();
    s.blocks = writer_.blocks_written();
    std::lock_guard lock(state_mutex_);
    s.path = path_;
    s.error = error_;
    s.ok = error_.empty();
    return s;
}

void Recorder::run() {
    // A thread inherits its creator's policy: make sure the writer never competes with the
    // loop at a real-time priority, whichever thread called start().
    sched_param sp{};
    sp.sched_priority = 0;
    ::pthread_setschedparam(::pthread_self(), SCHED_OTHER, &sp);

    using clock = std::chrono::steady_clock;
    auto last_flush = clock::now();
    std::uint64_t blocks_seen = writer_.blocks_written();
    bool start_noted = false;
    TickRecord t;
    EventRecord e;
    auto check = [this](bool ok) {
        if (!ok) note_error(writer_.error());
    };

    while (true) {
        // Read the flag before draining: once it is set no push is in flight, so a drain
        // that finds both queues empty afterwards has taken everything.
        const bool stopping = stop_requested_.load(std::memory_order_acquire);
        if (!stopping && held_.load(std::memory_order_acquire)) {
            std::this_thread::sleep_for(opts_.idle_sleep);
            continue;
        }
        std::size_t n = 0;
        if (!start_noted) {
            // The first record tells which tick the recording starts at; the start event
            // goes to the file before any other event.
            const bool got_tick = ticks_.try_pop(t);
            if (got_tick || events_.try_pop(e)) {
                const std::uint64_t first = got_tick ? t.tick : e.tick;
                check(writer_.append(make_event(first, EventKind::RecordStart, "record start: " + writer_.path())));
                start_noted = true;
                if (got_tick) {
                    check(writer_.append(t));
                    last_tick_ = t.tick;
                } else {
                    check(writer_.append(e));
                }
                ++n;
            }
        }
        while (events_.try_pop(e)) {
            check(writer_.append(e));
            ++n;
        }
        // At most one queue's worth per pass, so events and timed flushes are not starved.
        for (std::size_t i = 0; i < ticks_.capacity() && ticks_.try_pop(t); ++i) {
            check(writer_.append(t));
            last_tick_ = t.tick;
            ++n;
        }
        ticks_written_.store(writer_.ticks_written(), std::memory_order_relaxed);
        events_written_.store(writer_.events_written(), std::memory_order_relaxed);
        if (writer_.blocks_written() != blocks_seen) {
            blocks_seen = writer_.blocks_written();
            last_flush = clock::now();
        }
        if (n != 0) continue;
        if (stopping) break;
        const bool pending = writer_.pending_ticks() + writer_.pending_events() > 0;
        if (pending && clock::now() - last_flush >= opts_.flush_interval) {
            // Quiet or slow loop: bound how much a kill could lose.
            check(writer_.flush(opts_.sync_on_flush));
            blocks_seen = writer_.blocks_written();
            last_flush = clock::now();
        }
        std::this_thread::sleep_for(opts_.idle_sleep);
    }
}

}  // namespace suspd::daemon
