// The real comedilib behind the ComediApi seam: the only file that includes comedilib.h.
// (Do not define _COMEDILIB_STRICT_ABI: it hides the soft-calibration prototypes.)
#include <comedilib.h>

#include <cerrno>

#include "suspd/drivers/comedi_api.hpp"

namespace suspd::drivers {
namespace {

comedi_t* dev(ComediHandle h) noexcept { return static_cast<comedi_t*>(h); }

comedi_conversion_direction dir(ComediDirection d) noexcept {
    return d == ComediDirection::ToPhysical ? COMEDI_TO_PHYSICAL : COMEDI_FROM_PHYSICAL;
}

void to_poly(const comedi_polynomial_t& p, Poly* out) noexcept {
    *out = Poly{};
    const unsigned order = p.order < 3u ? p.order : 3u;
    for (unsigned i = 0; i <= order; ++i) out->c[i] = p.coefficients[i];
    out->origin = p.expansion_origin;
    out->order = static_cast<int>(order);
}

ComediHandle r_open(const char* path) { return comedi_open(path); }
int r_close(ComediHandle h) { return comedi_close(dev(h)); }
// comedilib does not set its own error number on every path (comedi_open when the
// DEVINFO ioctl fails, comedi_data_write): errno right after the call is always right.
int r_last_errno() { return errno; }
const char* r_board_name(ComediHandle h) { return comedi_get_board_name(dev(h)); }
int r_find_subdevice(ComediHandle h, int type, unsigned start) {
    return comedi_find_subdevice_by_type(dev(h), type, start);
}
int r_n_channels(ComediHandle h, unsigned sub) { return comedi_get_n_channels(dev(h), sub); }
int r_n_ranges(ComediHandle h, unsigned sub, unsigned chan) { return comedi_get_n_ranges(dev(h), sub, chan); }
lsampl_t r_maxdata(ComediHandle h, unsigned sub, unsigned chan) { return comedi_get_maxdata(dev(h), sub, chan); }
int r_lock(ComediHandle h, unsigned sub) { return comedi_lock(dev(h), sub); }
int r_unlock(ComediHandle h, unsigned sub) { return comedi_unlock(dev(h), sub); }
int r_reset(ComediHandle h, unsigned sub) { return comedi_reset(dev(h), sub); }
int r_data_write(ComediHandle h, unsigned sub, unsigned chan, unsigned range, unsigned aref, lsampl_t data) {
    return comedi_data_write(dev(h), sub, chan, range, aref, data);
}
int r_gate(ComediHandle h, unsigned sub, unsigned chan, unsigned gate, unsigned source) {
    return comedi_set_gate_source(dev(h), sub, chan, gate, source);
}
int r_other(ComediHandle h, unsigned sub, unsigned chan, unsigned other, unsigned source) {
    return comedi_set_other_source(dev(h), sub, chan, other, source);
}
int r_mode(ComediHandle h, unsigned sub, unsigned chan, unsigned mode) {
    return comedi_set_counter_mode(dev(h), sub, chan, mode);
}
int r_arm(ComediHandle h, unsigned sub, unsigned source) { return comedi_arm(dev(h), sub, source); }
int r_insnlist(ComediHandle h, comedi_insnlist* list) { return comedi_do_insnlist(dev(h), list); }
char* r_default_cal_path(ComediHandle h) { return comedi_get_default_calibration_path(dev(h)); }
ComediCalibration* r_parse_cal(const char* path) {
    return reinterpret_cast<ComediCalibration*>(comedi_parse_calibration_file(path));
}
int r_softcal(unsigned sub, unsigned chan, unsigned range, ComediDirection d, const ComediCalibration* cal,
              Poly* out) {
    comedi_polynomial_t p{};
    const int r = comedi_get_softcal_converter(sub, chan, range, dir(d),
                                               reinterpret_cast<const comedi_calibration_t*>(cal), &p);
    if (r == 0) to_poly(p, out);
    return r;
}
int r_hardcal(ComediHandle h, unsigned sub, unsigned chan, unsigned range, ComediDirection d, Poly* out) {
    comedi_polynomial_t p{};
    const int r = comedi_get_hardcal_converter(dev(h), sub, chan, range, dir(d), &p);
    if (r == 0) to_poly(p, out);
    return r;
}
void r_cleanup_cal(ComediCalibration* cal) {
    comedi_cleanup_calibration(reinterpret_cast<comedi_calibration_t*>(cal));
}

}  // namespace

ComediApi real_comedi_api() noexcept {
    ComediApi a{};
    a.open = r_open;
    a.close = r_close;
    a.last_errno = r_last_errno;
    a.get_board_name = r_board_name;
    a.find_subdevice_by_type = r_find_subdevice;
    a.get_n_channels = r_n_channels;
    a.get_n_ranges = r_n_ranges;
    a.get_maxdata = r_maxdata;
    a.lock = r_lock;
    a.unlock = r_unlock;
    a.reset = r_reset;
    a.data_write = r_data_write;
    a.set_gate_source = r_gate;
    a.set_other_source = r_other;
    a.set_counter_mode = r_mode;
    a.arm = r_arm;
    a.do_insnlist = r_insnlist;
    a.get_default_calibration_path = r_default_cal_path;
    a.parse_calibration_file = r_parse_cal;
    a.get_softcal_converter = r_softcal;
    a.get_hardcal_converter = r_hardcal;
    a.cleanup_calibration = r_cleanup_cal;
    return a;
}

}  // namespace suspd::drivers
