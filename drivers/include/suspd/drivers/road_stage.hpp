// The road servo's output stage every backend shares: the position command is clamped to the
// plate's stroke, a non-finite one holds the last, and the result becomes the drive's input
// voltage. Velocity, acceleration and the ramps in and out are the loop's job (it plans the
// road); this stage is the last line, so no command can ever leave the stroke.
#pragma once

#include "suspd/drivers/channel_map.hpp"

namespace suspd::drivers {

class RoadStage {
public:
    // No servo: stroke 0 (every command is the rest position), 0 V at rest.
    RoadStage() noexcept = default;
    // \note Not real-time safe (but cheap). The map's road_servo, already checked by
    // check_channel_map. last() starts at the rest position, 0 m.
    explicit RoadStage(const RoadServoChannel& c) noexcept
        : stroke_m_(c.stroke_m), volts_per_m_(c.volts_per_m), offset_v_(c.offset_v) {}

    // \note Real-time: the position to command (m from rest): a non-finite command holds
    // last(); else clamped to [-stroke, +stroke]. Does not change last(): call written() once
    // the write succeeded.
    double command(double road_m) noexcept;
    // \note Real-time: records the position actually commanded.
    void written(double road_m) noexcept { last_ = road_m; }
    // \note Real-time: the drive's input voltage for a position, offset_v + volts_per_m * m.
    double volts(double road_m) const noexcept { return offset_v_ + volts_per_m_ * road_m; }

    double last() const noexcept { return last_; }
    // The last command lay beyond the stroke and was clamped (false for a non-finite one).
    bool clamped() const noexcept { return clamped_; }
    double stroke() const noexcept { return stroke_m_; }
    double volts_per_m() const noexcept { return volts_per_m_; }
    double offset_v() const noexcept { return offset_v_; }

private:
    double stroke_m_ = 0.0, volts_per_m_ = 1.0, offset_v_ = 0.0;
    double last_ = 0.0;
    bool clamped_ = false;
};

}  // namespace suspd::drivers
