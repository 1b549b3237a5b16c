#include "bench_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace suspd::vmtest {
namespace {

[[noreturn]] void fail(const std::string& what) {
    throw std::runtime_error(what + ": " + comedi_strerror(comedi_errno()));
}

}  // namespace

BenchIo::BenchIo(const std::string& device, unsigned valve_ch, const SensorChannels& sensor_ch)
    : valve_ch_(valve_ch), sensor_ch_(sensor_ch) {
    // Each AO channel has one loopback: a shared channel would overwrite another signal.
    unsigned top = valve_ch;
    for (unsigned i = 0; i < kSensorCount; ++i) {
        top = std::max(top, sensor_ch[i]);
        if (sensor_ch[i] == valve_ch)
            throw std::runtime_error("the valve channel " + std::to_string(valve_ch) + " is also a sensor channel");
        for (unsigned j = 0; j < i; ++j)
            if (sensor_ch[i] == sensor_ch[j])
                throw std::runtime_error("sensor channel " + std::to_string(sensor_ch[i]) + " is used twice");
    }
    dev_ = comedi_open(device.c_str());
    if (dev_ == nullptr) fail("cannot open " + device);
    try {
        const char* board = comedi_get_board_name(dev_);
        if (board == nullptr || std::strcmp(board, "comedi_test") != 0)
            throw std::runtime_error(device + " is not a comedi_test board");
        const int ai = comedi_find_subdevice_by_type(dev_, COMEDI_SUBD_AI, 0);
        const int ao = comedi_find_subdevice_by_type(dev_, COMEDI_SUBD_AO, 0);
        if (ai < 0 || ao < 0) fail(device + ": no AI or AO subdevice");
        ai_ = static_cast<unsigned>(ai);
        ao_ = static_cast<unsigned>(ao);
        const int n = std::min(comedi_get_n_channels(dev_, ai_), comedi_get_n_channels(dev_, ao_));
        if (n <= static_cast<int>(top)) throw std::runtime_error(device + ": no channel " + std::to_string(top));
        maxdata_ = comedi_get_maxdata(dev_, ao_, 0);
        const comedi_range* r = comedi_get_range(dev_, ao_, 0, 0);
        if (r == nullptr || maxdata_ == 0) fail(device + ": no range 0 on AO");
        range_ = *r;
    } catch (...) {
        comedi_close(dev_);
        throw;
    }
    // comedilib turns codes 0 and maxdata into NaN by default; the valve may sit on a rail.
    comedi_set_global_oor_behavior(COMEDI_OOR_NUMBER);

    const lsampl_t zero = to_code(0.0);
    for (unsigned ch = 0; ch < kSensorCount; ++ch) {
        codes_[ch] = zero;
        write_insn_[ch] = comedi_insn{INSN_WRITE, 1, &codes_[ch], ao_, CR_PACK(sensor_ch_[ch], 0, AREF_GROUND), {}};
    }
    read_insn_ = comedi_insn{INSN_READ, 1, &valve_code_, ai_, CR_PACK(valve_ch_, 0, AREF_GROUND), {}};
}

BenchIo::~BenchIo() {
    if (dev_ != nullptr) comedi_close(dev_);
}

double BenchIo::to_volts(lsampl_t code) const noexcept {
    comedi_range r = range_;
    return comedi_to_phys(code, &r, maxdata_);
}

lsampl_t BenchIo::to_code(double volts) const noexcept {
    comedi_range r = range_;
    return comedi_from_phys(volts, &r, maxdata_);  // rounds, clamps to [0, maxdata]
}

bool BenchIo::read_valve(double& volts) noexcept {
    lsampl_t code = 0;
    if (!read_valve_code(code)) return false;
    volts = to_volts(code);
    return true;
}

bool BenchIo::read_valve_code(lsampl_t& code) noexcept {
    comedi_insnlist list{1, &read_insn_};
    if (comedi_do_insnlist(dev_, &list) != 1) return false;
    code = valve_code_;
    return true;
}

bool BenchIo::write_sensors(const std::array<double, kSensorCount>& volts) noexcept {
    for (unsigned ch = 0; ch < kSensorCount; ++ch)
        if (std::isfinite(volts[ch])) codes_[ch] = to_code(volts[ch]);
    comedi_insnlist list{kSensorCount, write_insn_.data()};
    return comedi_do_insnlist(dev_, &list) == static_cast<int>(kSensorCount);
}

bool BenchIo::write_valve(double volts) noexcept {
    if (!std::isfinite(volts)) return false;
    lsampl_t code = to_code(volts);
    comedi_insn insn{INSN_WRITE, 1, &code, ao_, CR_PACK(valve_ch_, 0, AREF_GROUND), {}};
    comedi_insnlist list{1, &insn};
    return comedi_do_insnlist(dev_, &list) == 1;
}

bool BenchIo::verify_loopback() noexcept {
    std::array<lsampl_t, kSensorCount> got{};
    std::array<comedi_insn, kSensorCount> insn{};
    for (unsigned ch = 0; ch < kSensorCount; ++ch)
        insn[ch] = comedi_insn{INSN_READ, 1, &got[ch], ai_, CR_PACK(sensor_ch_[ch], 0, AREF_GROUND), {}};
    comedi_insnlist list{kSensorCount, insn.data()};
    return comedi_do_insnlist(dev_, &list) == static_cast<int>(kSensorCount) && got == codes_;
}

}  // namespace suspd::vmtest
