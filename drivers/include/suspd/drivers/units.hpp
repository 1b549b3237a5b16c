// Raw data -> engineering units, shared by every backend (so the sim exercises it too):
// wrap-safe counter differencing, soft-calibrated volts, scaling, zeroing at rest.
#pragma once
#include <array>
#include <cstdint>

#include "suspd/drivers/channel_map.hpp"
#include "suspd/drivers/daq.hpp"

namespace suspd::drivers {

struct Engineering {
    double x_chassis = 0.0;  // m
    double x_wheel = 0.0;    // m
    double x_road = 0.0;     // m
    double acc = 0.0;        // m/s^2
    std::array<double, RawInputs::kMaxAi> volts{};  // per AI slot, after calibration
};

class Units {
public:
    // \note Not real-time safe.
    Units(const ChannelMap& map, const AiSlots& slots);
    // \note Real-time: converts one tick. The first call latches the counters' origin.
    Engineering convert(const RawInputs& raw) noexcept;
    // Zeroing at rest: feed `zero_samples` converted ticks, then commit the means as offsets.
    // \note Real-time, all four (sums only; the means replace any earlier offsets).
    void begin_zeroing() noexcept;
    void add_zero_sample(const Engineering& e) noexcept;
    bool zeroing_done() const noexcept;
    void commit_zero() noexcept;  // offsets of positions and acceleration
    const Engineering& zero() const noexcept { return zero_; }
    // Samples accepted since begin_zeroing() (non-finite ticks are skipped).
    int zero_count() const noexcept { return zn_; }
    // \note Real-time: the next convert() latches the counters' origin again (after a re-open).
    void reset_origin() noexcept { have_origin_ = false; }

private:
    double position(const PositionChannel& p, int slot, const Engineering& e) const noexcept;

    ChannelMap map_;
    AiSlots slots_;
    std::array<int, 4> slot_{};  // AI slot of chassis, wheel, road, accel (-1: none)
    bool have_origin_ = false;
    std::array<std::uint32_t, 2> last_raw_{};
    std::array<std::int64_t, 2> count_{};  // unwrapped counts since the origin
    Engineering zero_{};
    Engineering zsum_{};
    int zn_ = 0;
};

}  // namespace suspd::drivers
