// The replay backend: recorded raw inputs fed back tick by tick through the same
// conversion, estimator, supervisor and controller. It knows nothing of the recording
// file (the daemon's recording room adapts it to a ReplaySource); what it reproduces of
// the recorded backend is its output side: the valve stage (range, slew, safe voltage)
// and, for a simulated bench, the DAC's quantisation, so that last_written() is the
// value the recorded backend reported.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>

#include "suspd/drivers/daq.hpp"
#include "suspd/drivers/valve_stage.hpp"
#include "suspd/sim/sensors.hpp"

namespace suspd::drivers {

// One tick of recorded input, as read() hands it over.
struct ReplayFrame {
    RawInputs raw{};
    Status read_status = Status::Ok;  // a recorded read failure is replayed as one
    bool write_fails = false;         // the recorded tick's valve write failed (errno lost)
};

// Where the frames come from. \note next() is called on the real-time side.
class ReplaySource {
public:
    virtual ~ReplaySource() = default;
    // \note Real-time: the next frame; false when none is available (see ended()).
    virtual bool next(ReplayFrame& out) noexcept = 0;
    // True once the recording is exhausted (false while the source only fell behind).
    virtual bool ended() const noexcept = 0;
    // \note Not real-time: back to the first frame (open() calls it).
    virtual void rewind() = 0;
};

struct ReplayDaqConfig {
    AiSlots slots{};          // the recorded calibration and slot order (the header's "daq")
    double control_rate_hz = 1000.0;
    // The recorded backend's AO quantisation: 0 bits for none (the card's backend reports
    // the volts it converted to a code; the simulated bench reports the code's volts).
    int dac_bits = 0;
    double dac_vmin = -10.0, dac_vmax = 10.0;
};

class ReplayDaq final : public Daq {
public:
    // \note Not real-time safe. Throws DaqError on a bad rate or DAC range.
    ReplayDaq(ReplayDaqConfig cfg, std::unique_ptr<ReplaySource> source);

    const char* backend() const noexcept override { return "replay"; }
    // \note Not real-time safe. Validates the map, rewinds the source, writes safe.
    void open(const ChannelMap& map) override;
    void close() noexcept override;
    const AiSlots& ai_slots() const noexcept override { return cfg_.slots; }

    // \note Real-time: the next recorded frame. ReadError once the source has none
    // (ended() tells an exhausted recording from a source that fell behind).
    Status read(RawInputs& out) noexcept override;
    // \note Real-time: the valve stage, then the recorded backend's quantisation.
    // WriteError where the recorded write failed (first write of that tick only).
    Status write(double valve_volts) noexcept override;
    Status safe() noexcept override;
    double last_written() const noexcept override { return valve_stage_.last(); }
    bool valve_clamped() const noexcept override { return valve_stage_.clamped(); }

    bool ended() const noexcept { return source_->ended(); }
    // Reads that found no frame although the recording had not ended (a slow prefetch).
    std::uint64_t underruns() const noexcept { return underruns_; }
    std::uint64_t frames() const noexcept { return frames_; }

private:
    double quantise(double v) const noexcept;
    void drive(double v) noexcept { valve_stage_.written(quantise(v)); }

    ReplayDaqConfig cfg_;
    std::unique_ptr<ReplaySource> source_;
    ValveStage valve_stage_{};
    ReplayFrame frame_{};
    bool open_ = false;
    bool write_pending_fail_ = false;
    std::optional<sim::Converter> dac_;  // the simulated bench's DAC (its Converter)
    std::uint64_t underruns_ = 0, frames_ = 0;
};

}  // namespace suspd::drivers
