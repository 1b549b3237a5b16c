// The recorder's writer thread and the loop-facing push().
#include "suspd/recording/recorder.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <system_error>

namespace suspd::daemon {

using Clock = std::chrono::steady_clock;

struct Recorder::Timers {
    Clock::time_point last_flush, last_sync;
    std::uint64_t blocks_seen = 0;    // the writer's block count at the last flush
    std::uint64_t synced_offset = 0;  // the file's good length at the last sync
    bool start_noted = false;         // the RecordStart event is written
};

Recorder::Recorder() : Recorder(Options{}) {}

Recorder::Recorder(Options opts)
    : opts_(std::move(opts)),
      ticks_(opts_.tick_capacity),
      events_(opts_.event_capacity),
      writer_(opts_.block_ticks, opts_.block_events) {
    writer_.set_io(opts_.io);
}

Recorder::~Recorder() { stop(); }

std::string Recorder::last_error() const {
    std::lock_guard lock(state_mutex_);
    return error_;
}

std::string Recorder::path() const {
    std::lock_guard lock(state_mutex_);
    return path_;
}

RecorderHealth Recorder::health() const {
    std::lock_guard lock(state_mutex_);
    return health_;
}

void Recorder::note_error(const std::string& e) {
    std::lock_guard lock(state_mutex_);
    if (error_.empty()) error_ = e;  // the first error is the informative one
}

void Recorder::check(bool ok) {
    if (!ok) note_error(writer_.error());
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
        health_ = {};
    }
    lost_ticks_.store(0);
    write_errors_.store(0);
    const bool opened = writer_.open(path, header_json, mode);
    outage_ = {};
    publish_health(true);
    if (!opened) {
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
    std::string stop_text = "record stop: " + std::to_string(writer_.ticks_written() + writer_.pending_ticks()) +
                            " ticks, " + std::to_string(s.tick_drops) + " tick drops, " +
                            std::to_string(s.event_drops) + " event drops";
    if (writer_.lost_ticks() + writer_.lost_events() != 0)
        stop_text += ", " + std::to_string(writer_.lost_ticks()) + " ticks and " +
                     std::to_string(writer_.lost_events()) + " events lost to write errors";
    writer_.append(make_event(last_tick_, EventKind::RecordStop, stop_text));
    if (!writer_.close(true)) note_error(writer_.error());
    publish_health(true);
    ticks_written_.store(writer_.ticks_written());
    events_written_.store(writer_.events_written());
    s.ticks = writer_.ticks_written();
    s.events = writer_.events_written();
    s.blocks = writer_.blocks_written();
    s.write_errors = writer_.write_errors();
    s.lost_blocks = writer_.lost_blocks();
    s.lost_ticks = writer_.lost_ticks();
    s.lost_events = writer_.lost_events();
    std::lock_guard lock(state_mutex_);
    s.path = path_;
    s.error = error_;
    s.ok = error_.empty();
    return s;
}

// Copies the writer's health where health() reads it, when something in it changed.
void Recorder::publish_health(bool force) {
    lost_ticks_.store(writer_.lost_ticks(), std::memory_order_relaxed);
    write_errors_.store(writer_.write_errors(), std::memory_order_relaxed);
    const std::uint64_t now[4] = {writer_.write_errors(), writer_.syncs(), writer_.sync_errors(),
                                  writer_.failing() ? 1u : 0u};
    if (!force && std::equal(now, now + 4, published_)) return;
    std::copy(now, now + 4, published_);
    std::lock_guard lock(state_mutex_);
    health_.write_errors = writer_.write_errors();
    health_.lost_blocks = writer_.lost_blocks();
    health_.lost_ticks = writer_.lost_ticks();
    health_.lost_events = writer_.lost_events();
    health_.failing = writer_.failing();
    health_.syncs = writer_.syncs();
    health_.sync_errors = writer_.sync_errors();
    health_.last_sync_ok = writer_.last_sync_ok();
    health_.first_error = writer_.error();
    health_.last_error = writer_.last_error();
}

// Notes an outage of the disk in the recording itself: when the first block write fails
// (best effort: the disk may refuse this event too) and when a block lands again (then
// with what the outage cost).
void Recorder::watch_writer() {
    Outage& o = outage_;
    if (!o.active && writer_.write_errors() != o.errors) {
        o.active = true;
        o.cause = writer_.last_cause();
        note_write_event("recording: write failed: ");
    }
    if (o.active && !writer_.failing()) {
        note_write_event("recording: writes resumed after: ");
        o = {false, writer_.write_errors(), writer_.lost_blocks(), writer_.lost_ticks(), writer_.lost_events(), {}};
    }
}

void Recorder::note_write_event(const char* what) {
    const Outage& o = outage_;
    const std::uint64_t blocks = writer_.lost_blocks() - o.blocks, ticks = writer_.lost_ticks() - o.ticks,
                        events = writer_.lost_events() - o.events;
    std::string text = what + o.cause + "; " + std::to_string(blocks) + (blocks == 1 ? " block (" : " blocks (") +
                       std::to_string(ticks) + " ticks";
    if (events != 0) text += ", " + std::to_string(events) + " events";
    text += ") lost";
    check(writer_.append(make_event(last_tick_, EventKind::Note, text)));
}

// One pass over both queues; returns how many records it took.
std::size_t Recorder::drain(Timers& tm) {
    std::size_t n = 0;
    TickRecord t;
    EventRecord e;
    if (!tm.start_noted) {
        // The first record tells which tick the recording starts at; the start event
        // goes to the file before any other event.
        const bool got_tick = ticks_.try_pop(t);
        if (got_tick || events_.try_pop(e)) {
            const std::uint64_t first = got_tick ? t.tick : e.tick;
            check(writer_.append(make_event(first, EventKind::RecordStart, "record start: " + writer_.path())));
            tm.start_noted = true;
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
    return n;
}

// The timed flush (a quiet or slow loop: bound how much a kill could lose) and the timed
// sync (bound how much a power loss could lose). While the disk refuses blocks, partial
// blocks wait for it instead (a write now would only lose them, and with them the note
// of the failure): the next full block tries the disk again, and stop() flushes anyway.
void Recorder::timed_work(Timers& tm) {
    const Clock::time_point now = opts_.clock ? opts_.clock() : Clock::now();
    if (writer_.blocks_written() != tm.blocks_seen) {
        tm.blocks_seen = writer_.blocks_written();
        tm.last_flush = now;
    }
    const bool pending = writer_.pending_ticks() + writer_.pending_events() > 0;
    // Only a sync that happens restarts the interval: after a quiet spell the first new
    // data is synced at once, and no data waits longer than sync_interval.
    const bool unsynced = pending || writer_.good_offset() != tm.synced_offset;
    if (opts_.sync_interval.count() > 0 && unsynced && now - tm.last_sync >= opts_.sync_interval) {
        check(writer_.failing() ? writer_.sync() : writer_.flush(true));
        tm.last_sync = tm.last_flush = now;
        tm.synced_offset = writer_.good_offset();
        tm.blocks_seen = writer_.blocks_written();
        return;
    }
    if (pending && !writer_.failing() && now - tm.last_flush >= opts_.flush_interval) {
        check(writer_.flush(false));
        tm.blocks_seen = writer_.blocks_written();
        tm.last_flush = now;
    }
}

void Recorder::run() {
    // A thread inherits its creator's policy: make sure the writer never competes with the
    // loop at a real-time priority, whichever thread called start().
    sched_param sp{};
    sp.sched_priority = 0;
    ::pthread_setschedparam(::pthread_self(), SCHED_OTHER, &sp);

    Timers tm;
    tm.last_flush = tm.last_sync = opts_.clock ? opts_.clock() : Clock::now();
    tm.blocks_seen = writer_.blocks_written();
    tm.synced_offset = writer_.good_offset();
    while (true) {
        // Read the flag before draining: once it is set no push is in flight, so a drain
        // that finds both queues empty afterwards has taken everything.
        const bool stopping = stop_requested_.load(std::memory_order_acquire);
        if (!stopping && held_.load(std::memory_order_acquire)) {
            std::this_thread::sleep_for(opts_.idle_sleep);
            continue;
        }
        const std::size_t n = drain(tm);
        if (!stopping) timed_work(tm);
        watch_writer();
        publish_health(false);
        if (n != 0) continue;
        if (stopping) break;
        std::this_thread::sleep_for(opts_.idle_sleep);
    }
}

}  // namespace suspd::daemon
