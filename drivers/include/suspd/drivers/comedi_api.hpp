// The thin seam between the Comedi backend and comedilib: exactly the calls the backend
// makes, as function pointers, so tests can put a fake 6229 behind it.
// Only comedi_api_real.cpp includes comedilib.h; this header needs only the kernel ABI
// header comedi.h (instruction structs, CR_PACK, the NI_GPCT_* constants).
#pragma once
#include <comedi.h>

#include "suspd/drivers/daq.hpp"

namespace suspd::drivers {

using ComediHandle = void*;  // a comedi_t* behind the seam
struct ComediCalibration;    // an opaque comedi_calibration_t

enum class ComediDirection { ToPhysical, FromPhysical };  // COMEDI_TO_PHYSICAL / _FROM_PHYSICAL

struct ComediApi {
    // comedi_open / comedi_close
    ComediHandle (*open)(const char* path);
    int (*close)(ComediHandle h);
    // errno as left by the call that just failed (read at once; thread-local).
    int (*last_errno)();
    // Device and subdevice queries.
    const char* (*get_board_name)(ComediHandle h);
    int (*find_subdevice_by_type)(ComediHandle h, int type, unsigned start);
    int (*get_n_channels)(ComediHandle h, unsigned sub);
    int (*get_n_ranges)(ComediHandle h, unsigned sub, unsigned chan);
    lsampl_t (*get_maxdata)(ComediHandle h, unsigned sub, unsigned chan);
    // comedi_lock / comedi_unlock: 0, or -1 with errno (EBUSY: locked by another open file,
    // or by this one already). While a subdevice is locked, the kernel refuses every
    // instruction on it from any other open file with EACCES; comedi_close releases it.
    int (*lock)(ComediHandle h, unsigned sub);
    int (*unlock)(ComediHandle h, unsigned sub);
    // Counter set-up (INSN_CONFIG wrappers) and single writes.
    int (*reset)(ComediHandle h, unsigned sub);
    int (*data_write)(ComediHandle h, unsigned sub, unsigned chan, unsigned range, unsigned aref,
                      lsampl_t data);
    int (*set_gate_source)(ComediHandle h, unsigned sub, unsigned chan, unsigned gate, unsigned source);
    int (*set_other_source)(ComediHandle h, unsigned sub, unsigned chan, unsigned other, unsigned source);
    int (*set_counter_mode)(ComediHandle h, unsigned sub, unsigned chan, unsigned mode);
    int (*arm)(ComediHandle h, unsigned sub, unsigned source);
    // One ioctl for a whole list of instructions; returns how many completed (all of them),
    // or -1 with errno of the first failing one (ETIME: an AI conversion timed out).
    int (*do_insnlist)(ComediHandle h, comedi_insnlist* list);
    // Soft calibration. The default path is malloc'd: release it with std::free.
    char* (*get_default_calibration_path)(ComediHandle h);
    ComediCalibration* (*parse_calibration_file)(const char* path);
    int (*get_softcal_converter)(unsigned sub, unsigned chan, unsigned range, ComediDirection dir,
                                 const ComediCalibration* cal, Poly* out);
    int (*get_hardcal_converter)(ComediHandle h, unsigned sub, unsigned chan, unsigned range,
                                 ComediDirection dir, Poly* out);
    void (*cleanup_calibration)(ComediCalibration* cal);
};

// The real comedilib behind the seam.
ComediApi real_comedi_api() noexcept;

}  // namespace suspd::drivers
