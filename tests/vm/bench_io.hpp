// The bench emulator's side of a comedi_test device: it writes the four "sensor" voltages to
// AO channels (by default 0-3; the controller reads them back on the same AI channels) and
// reads the controller's valve output, written to AO valve_ch, through the AI loopback of that
// channel. Range 0 (+-10 V) throughout.
#pragma once
#include <comedilib.h>

#include <array>
#include <string>

namespace suspd::vmtest {

// Index of each emulated sensor signal in the arrays below.
enum SensorChannel : unsigned { kChassis = 0, kWheel = 1, kRoad = 2, kAccel = 3, kSensorCount = 4 };
using SensorChannels = std::array<unsigned, kSensorCount>;  // AO/AI channel of each signal
inline constexpr SensorChannels kDefaultSensorChannels{0, 1, 2, 3};

class BenchIo {
public:
    // \note Not real-time safe. Opens the device, checks it is a comedi_test board with AI and
    // AO subdevices covering the sensor channels and valve_ch, all distinct; throws
    // std::runtime_error otherwise. Writes nothing.
    BenchIo(const std::string& device, unsigned valve_ch, const SensorChannels& sensor_ch = kDefaultSensorChannels);
    ~BenchIo();
    BenchIo(const BenchIo&) = delete;
    BenchIo& operator=(const BenchIo&) = delete;

    // \note Real-time: one insnlist of one AI read; false if the ioctl failed.
    bool read_valve(double& volts) noexcept;
    // The raw code of the valve channel's loopback (one AI read); false if the ioctl failed.
    bool read_valve_code(lsampl_t& code) noexcept;
    // \note Real-time: one insnlist of four AO writes (codes rounded and clamped to the range;
    // a non-finite voltage keeps that channel's previous code); false if the ioctl failed.
    bool write_sensors(const std::array<double, kSensorCount>& volts) noexcept;
    // \note Not real-time safe. Drives the valve channel as if the controller had.
    bool write_valve(double volts) noexcept;
    // Reads the sensor channels' AI back and compares them with the codes last written (true when equal).
    bool verify_loopback() noexcept;

    const std::array<lsampl_t, kSensorCount>& last_codes() const noexcept { return codes_; }
    double to_volts(lsampl_t code) const noexcept;
    lsampl_t to_code(double volts) const noexcept;
    lsampl_t maxdata() const noexcept { return maxdata_; }
    const comedi_range& range() const noexcept { return range_; }
    const SensorChannels& sensor_channels() const noexcept { return sensor_ch_; }

private:
    comedi_t* dev_ = nullptr;
    unsigned ai_ = 0, ao_ = 0, valve_ch_ = 0;
    SensorChannels sensor_ch_{};
    lsampl_t maxdata_ = 0;
    comedi_range range_{};  // AO and AI range 0
    // Prepared once: the tick only fills in data.
    std::array<comedi_insn, kSensorCount> write_insn_{};
    std::array<lsampl_t, kSensorCount> codes_{};
    comedi_insn read_insn_{};
    lsampl_t valve_code_ = 0;
};

}  // namespace suspd::vmtest
