// The DAQ interface every backend (comedi, sim, replay) implements.
#pragma once
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "suspd/drivers/channel_map.hpp"

namespace suspd::drivers {

// Raw data of one tick, exactly as the card hands it over.
struct RawInputs {
    static constexpr int kMaxAi = 4;  // road, accel, and up to two analog positions
    std::array<std::uint32_t, 2> counter{};  // 32-bit counter registers (cast to int32 = signed count)
    std::array<std::uint32_t, kMaxAi> ai{};  // ADC codes, in the order of Daq::ai_slots()
    std::int64_t t_ns = 0;                   // backend's timestamp of the read (ns)
};

// Recorded as a uint8 (`daq_status`): the numbers never change.
enum class Status : std::uint8_t {
    Ok = 0,
    ReadError = 1,   // the read failed (errno in Daq::last_errno())
    Timeout = 2,     // an AI conversion timed out (ETIME from the read ioctl)
    WriteError = 3,  // the valve write failed (errno in Daq::last_errno())
    NotOpen = 4,
};
const char* to_string(Status s) noexcept;

// Raised by the non-real-time side only; the message says what to do.
class DaqError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Raw code -> volts of one AI channel, or volts -> raw code of the valve: a polynomial
// in (raw - origin) of degree <= 3, as comedilib's soft calibration gives it.
struct Poly {
    std::array<double, 4> c{0.0, 1.0, 0.0, 0.0};
    double origin = 0.0;
    int order = 1;
    double eval(double x) const noexcept {
        const double d = x - origin;
        double y = 0.0;
        for (int i = order; i >= 0; --i) y = y * d + c[i];
        return y;
    }
};

// Which physical signal each AI slot of RawInputs::ai holds, and its raw->volts polynomial.
struct AiSlots {
    enum class Signal : std::uint8_t { Chassis, Wheel, Road, Accel };
    int count = 0;
    std::array<Signal, RawInputs::kMaxAi> signal{};
    std::array<Poly, RawInputs::kMaxAi> to_volts{};
    std::uint32_t maxdata = 65535;
};

class Daq {
public:
    virtual ~Daq() = default;
    virtual const char* backend() const noexcept = 0;  // "comedi", "sim", "replay"

    // --- non-real-time side ---
    // Opens and configures the device for the map; throws DaqError naming the cause.
    virtual void open(const ChannelMap& map) = 0;
    virtual void close() noexcept = 0;
    // The AI slot layout and calibration in force after open().
    virtual const AiSlots& ai_slots() const noexcept = 0;

    // --- real-time side: never throws, never allocates ---
    // \note Real-time: reads every input of one tick (one ioctl on the card).
    virtual Status read(RawInputs& out) noexcept = 0;
    // \note Real-time: writes the valve voltage (clamped to the valve's range).
    virtual Status write(double valve_volts) noexcept = 0;
    // \note Real-time: writes the valve voltage and the road servo's position command (m from
    // rest) together: on the card, one instruction list (one ioctl). The road command is
    // clamped to the servo's stroke, a non-finite one holds the last. Without a road servo
    // (map.road_servo.enabled false, or a backend that has none) it is write(valve_volts).
    virtual Status write_outputs(double valve_volts, double road_m) noexcept {
        (void)road_m;
        return write(valve_volts);
    }
    // Whether open() wired a road servo (then write_outputs drives it).
    virtual bool has_road_servo() const noexcept { return false; }
    // m, the road command last written (0, the rest position, before any).
    virtual double last_road() const noexcept { return 0.0; }
    // \note Real-time and async-exit safe: writes the configured safe voltage. It does not
    // move the road servo (a step home would be the worst thing to do to the plate): the
    // loop ramps the road home before it stops.
    virtual Status safe() noexcept = 0;
    // The voltage last written (what the valve is being driven with).
    virtual double last_written() const noexcept = 0;
    // \note Real-time: the last write's command lay outside the valve's range and was clamped
    // (the valve saturated); false after safe() and for a non-finite command.
    virtual bool valve_clamped() const noexcept { return false; }
    // \note Real-time: errno of the last failed read/write (0 if none, or for a backend
    // without one).
    virtual int last_errno() const noexcept { return 0; }

    // --- non-real-time side ---
    // What open() fell back on (e.g. no calibration file), for the caller to log; empty by default.
    virtual const std::vector<std::string>& warnings() const noexcept;
};

}  // namespace suspd::drivers
