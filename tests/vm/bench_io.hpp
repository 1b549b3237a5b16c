// The bench emulator's side of a comedi_test device: it writes the "sensor" voltages to AO 0-3
// (read back by the controller on AI 0-3) and reads the controller's valve output, written to
// AO valve_ch, through the AI loopback of that channel. Range 0 (+-10 V) throughout.
#pragma once
#include <comedilib.h>

#include <array>
#include <string>

namespace suspd::vmtest {

// AO/AI channel of each emulated sensor signal.
enum SensorChannel : unsigned { kChassis = 0, kWheel = 1, kRoad = 2, kAccel = 3, kSensorCount = 4 };

class BenchIo {
public:
    // \note Not real-time safe. Opens the device, checks it is a comedi_test board with AI and
    // AO subdevices covering channels 0-3 and valve_ch; throws std::runtime_error otherwise.
    BenchIo(const std::string& device, unsigned valve_ch);
    ~BenchIo();
    BenchIo(const BenchIo&) = delete;
    BenchIo& operator=(const BenchIo&) = delete;

    // \note Real-time: one insnlist of one AI read; false if the ioctl failed.
    bool read_valve(double& volts) noexcept;
    // \note Real-time: one insnlist of four AO writes (codes rounded and clamped to the range;
    // a non-finite voltage keeps that channel's previous code); false if the ioctl failed.
    bool write_sensors(const std::array<double, kSensorCount>& volts) noexcept;
    // \note Not real-time safe. Drives the valve channel as if the controller had.
    bool write_valve(double volts) noexcept;
    // Reads AI 0-3 back and compares them with the codes last written (true when equal).
    bool verify_loopback() noexcept;

    const std::array<lsampl_t, kSensorCount>& last_codes() const noexcept { return codes_; }
    double to_volts(lsampl_t code) const noexcept;
    lsampl_t to_code(double volts) const noexcept;

private:
    comedi_t* dev_ = nullptr;
    unsigned ai_ = 0, ao_ = 0, valve_ch_ = 0;
    lsampl_t maxdata_ = 0;
    comedi_range range_{};  // AO and AI range 0
    // Prepared once: the tick only fills in data.
    std::array<comedi_insn, kSensorCount> write_insn_{};
    std::array<lsampl_t, kSensorCount> codes_{};
    comedi_insn read_insn_{};
    lsampl_t valve_code_ = 0;
};

}  // namespace suspd::vmtest
