// Raw counts and codes -> metres and m/s^2, the one conversion every backend goes through.
#include "suspd/drivers/units.hpp"

#include <cmath>
#include <limits>

#include "suspd/drivers/ai_layout.hpp"

namespace suspd::drivers {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool finite(const Engineering& e) noexcept {
    return std::isfinite(e.x_chassis) && std::isfinite(e.x_wheel) && std::isfinite(e.x_road) &&
           std::isfinite(e.acc);
}
}  // namespace

Units::Units(const ChannelMap& map, const AiSlots& slots) : map_(map), slots_(slots) {
    slot_ = {slot_of(slots_, Signal::Chassis), slot_of(slots_, Signal::Wheel), slot_of(slots_, Signal::Road),
             slot_of(slots_, Signal::Accel)};
}

double Units::position(const PositionChannel& p, int slot, const Engineering& e) const noexcept {
    if (p.kind == PositionChannel::Kind::Counter) {
        const auto k = static_cast<std::size_t>(p.counter.counter & 1);
        return static_cast<double>(p.counter.direction) * static_cast<double>(count_[k]) * p.counter.m_per_count;
    }
    if (slot < 0) return kNaN;  // an analog position without a slot: the layout does not match the map
    return p.analog.gain * e.volts[static_cast<std::size_t>(slot)] + p.analog.offset;
}

Engineering Units::convert(const RawInputs& raw) noexcept {
    Engineering e{};
    for (int i = 0; i < slots_.count && i < RawInputs::kMaxAi; ++i) {
        const auto u = static_cast<std::size_t>(i);
        // A code above maxdata cannot come from the ADC: report it as NaN, never as a value.
        e.volts[u] = raw.ai[u] > slots_.maxdata ? kNaN : slots_.to_volts[u].eval(static_cast<double>(raw.ai[u]));
    }

    if (!have_origin_) {
        last_raw_ = raw.counter;
        count_ = {0, 0};
        have_origin_ = true;
    } else {
        for (std::size_t k = 0; k < 2; ++k) {
            // The modular difference of two 32-bit registers, read as signed, is the motion
            // since the last tick whatever wrap (2^31 or 2^32) lies between them.
            const auto step = static_cast<std::int32_t>(raw.counter[k] - last_raw_[k]);
            count_[k] += step;
            last_raw_[k] = raw.counter[k];
        }
    }

    e.x_chassis = position(map_.chassis, slot_[0], e) - zero_.x_chassis;
    e.x_wheel = position(map_.wheel, slot_[1], e) - zero_.x_wheel;
    e.x_road = position(map_.road, slot_[2], e) - zero_.x_road;
    const double acc_v = slot_[3] < 0 ? kNaN : e.volts[static_cast<std::size_t>(slot_[3])];
    e.acc = map_.accel.gain * acc_v + map_.accel.offset - zero_.acc;
    return e;
}

void Units::begin_zeroing() noexcept {
    zsum_ = Engineering{};
    zn_ = 0;
}

void Units::add_zero_sample(const Engineering& e) noexcept {
    // A corrupt tick must not poison the offsets: skip it.
    if (!finite(e)) return;
    // Sum the values before the current offsets, so zeroing twice gives the same result.
    zsum_.x_chassis += e.x_chassis + zero_.x_chassis;
    zsum_.x_wheel += e.x_wheel + zero_.x_wheel;
    zsum_.x_road += e.x_road + zero_.x_road;
    zsum_.acc += e.acc + zero_.acc;
    ++zn_;
}

bool Units::zeroing_done() const noexcept { return zn_ >= (map_.zero_samples > 0 ? map_.zero_samples : 1); }

void Units::commit_zero() noexcept {
    if (zn_ <= 0) return;
    const double n = static_cast<double>(zn_);
    zero_.x_chassis = zsum_.x_chassis / n;
    zero_.x_wheel = zsum_.x_wheel / n;
    zero_.x_road = zsum_.x_road / n;
    zero_.acc = zsum_.acc / n;
}

}  // namespace suspd::drivers
