// A recording as input: what its header says about the run it came from, and its ticks as
// the replay backend's frames (drivers/replay_daq.hpp), either one at a time from the
// caller (flat-out replay) or prefetched on a thread (`suspd run --backend replay`).
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "suspd/drivers/replay_daq.hpp"
#include "suspd/realtime/spsc_queue.hpp"
#include "suspd/realtime/tick_record.hpp"
#include "suspd/recording/recording.hpp"

namespace suspd::daemon {

// The header's account of the run (docs/recording.md). Missing keys stay empty.
struct RecordedSetup {
    std::string origin;         // "run" (a daemon config, `config`) or "sim" (a scenario, `scenario`)
    std::string backend;        // whose inputs the ticks hold: comedi | sim
    double rate_hz = 0.0;
    bool have_slots = false;
    drivers::AiSlots slots{};   // the calibration in force (`daq`)
    std::string config_text;    // origin run: the effective daemon config
    nlohmann::json scenario;    // origin sim: {"name", "file", "text", "sets"}
    nlohmann::json gains;       // the gains at the first tick
    std::string controller;     // selected at start
    std::string suspd_version;
    std::string build;          // build.git, "" if absent
};

// Throws std::runtime_error naming the key when the header lacks what a replay needs
// (rate_hz, daq) or holds it in the wrong type.
RecordedSetup parse_recorded_setup(const std::string& header_json);
// The replay backend's configuration for these ticks: the recorded calibration, rate and
// the recorded backend's AO quantisation (the simulated bench's 16-bit DAC).
drivers::ReplayDaqConfig replay_daq_config(const RecordedSetup& s);

// One recorded tick as a frame. `prev` is the tick before (null at the first): a
// DaqError latched on a good read is the valve write that failed.
// \note Real-time: no allocation.
drivers::ReplayFrame replay_frame(const TickRecord& r, const TickRecord* prev) noexcept;

// The flat-out driver hands each frame over just before the tick that reads it.
class HandedFrame final : public drivers::ReplaySource {
public:
    void set(const drivers::ReplayFrame& f) noexcept {
        frame_ = f;
        full_ = true;
    }
    void finish() noexcept { ended_ = true; }
    bool next(drivers::ReplayFrame& out) noexcept override {
        if (!full_) return false;
        out = frame_;
        full_ = false;
        return true;
    }
    bool ended() const noexcept override { return ended_ && !full_; }
    void rewind() override {
        full_ = false;
        ended_ = false;
    }

private:
    drivers::ReplayFrame frame_{};
    bool full_ = false, ended_ = false;
};

// Reads the recording on its own thread into a ring of frames the loop pops without
// blocking: the loop's only I/O stays the DAQ. A ring that runs dry before the end is an
// underrun (the tick reads ReadError, the supervisor faults), never a wait.
class PrefetchedRecording final : public drivers::ReplaySource {
public:
    // \note Not real-time. Throws std::runtime_error if the file is not a recording.
    explicit PrefetchedRecording(std::string path, std::size_t ring_frames = 1u << 16);
    ~PrefetchedRecording() override;
    PrefetchedRecording(const PrefetchedRecording&) = delete;
    PrefetchedRecording& operator=(const PrefetchedRecording&) = delete;

    bool next(drivers::ReplayFrame& out) noexcept override;
    bool ended() const noexcept override;
    void rewind() override;  // joins the thread, reopens the file, starts again
    // How the file ended, once read to its end (torn and corrupt tails read as far as they go).
    std::string tail_message() const;

private:
    void stop_thread() noexcept;
    void produce() noexcept;

    std::string path_;
    SpscQueue<drivers::ReplayFrame> ring_;
    RecordingReader reader_;
    std::thread thread_;
    std::atomic<bool> stop_{false}, done_{false};
    std::string tail_;  // written by the thread before done_ (release), read after (acquire)
};

}  // namespace suspd::daemon
