// Two sinks for the loop's one: every record goes to the primary (the recorder) and then
// to the secondary (the live telemetry). The loop's drop count and push() result are the
// primary's, so status and the recording's accounting read as they did with one sink; the
// secondary counts its own drops.
#pragma once
#include <cstdint>

#include "suspd/realtime/tick_sink.hpp"

namespace suspd::daemon {

class TickTee final : public TickSink {
public:
    // Either may be null (that side is skipped). Both outlive the tee.
    TickTee(TickSink* primary, TickSink* secondary) noexcept : primary_(primary), secondary_(secondary) {}

    // \note Real-time: as safe as the two sinks' push() (both never block nor allocate).
    bool push(const TickRecord& r) noexcept override {
        const bool ok = primary_ == nullptr || primary_->push(r);
        if (secondary_ != nullptr) (void)secondary_->push(r);
        return ok;
    }
    std::uint64_t drops() const noexcept override { return primary_ != nullptr ? primary_->drops() : 0; }

private:
    TickSink* primary_;
    TickSink* secondary_;
};

}  // namespace suspd::daemon
