// ComediDaq set-up (non-real-time): subdevices, ranges, calibration, counters, the tick's lists.
#include <string>

#include "comedi_common.hpp"
#include "suspd/drivers/ai_layout.hpp"
#include "suspd/drivers/comedi_daq.hpp"

namespace suspd::drivers {
namespace {

std::string str(int v) { return std::to_string(v); }

unsigned aref_bits(Aref a) noexcept {
    switch (a) {
        case Aref::Ground: return AREF_GROUND;
        case Aref::Common: return AREF_COMMON;
        case Aref::Diff: return AREF_DIFF;
        case Aref::Other: return AREF_OTHER;
    }
    return AREF_GROUND;
}

constexpr int kPfiChannels = 16;  // the M-series PFI subdevice: a DIO subdevice of 16 channels

}  // namespace

void ComediDaq::find_subdevices(ComediHandle h, const ChannelMap& map) {
    const char* name = api_.get_board_name(h);
    board_ = name != nullptr ? name : "";
    const std::string where = "board '" + board_ + "' on " + map.device;
    if (!map.board.empty() && board_ != map.board)
        throw DaqError("board mismatch on " + map.device + ": the card is '" + board_ + "' but the channel map expects '" +
                       map.board + "'. Use the right device, or set `board` in the channel map if this card is intended");

    ai_sub_ = api_.find_subdevice_by_type(h, COMEDI_SUBD_AI, 0);
    if (ai_sub_ < 0) throw DaqError(where + " has no analog-input subdevice: the accelerometer cannot be read");
    ao_sub_ = api_.find_subdevice_by_type(h, COMEDI_SUBD_AO, 0);
    if (ao_sub_ < 0) throw DaqError(where + " has no analog-output subdevice: the valve cannot be driven");

    // The second counter is the next COUNTER subdevice after the first.
    counter_sub_ = {-1, -1};
    counter_sub_[0] = api_.find_subdevice_by_type(h, COMEDI_SUBD_COUNTER, 0);
    if (counter_sub_[0] >= 0)
        counter_sub_[1] = api_.find_subdevice_by_type(h, COMEDI_SUBD_COUNTER, static_cast<unsigned>(counter_sub_[0] + 1));
    const int n_counters = counter_sub_[0] < 0 ? 0 : (counter_sub_[1] < 0 ? 1 : 2);

    const int ai_n = api_.get_n_channels(h, static_cast<unsigned>(ai_sub_));
    const int ao_n = api_.get_n_channels(h, static_cast<unsigned>(ao_sub_));
    if (std::string r = check_channel_map(map, n_counters, ai_n < 0 ? 0 : ai_n, ao_n < 0 ? 0 : ao_n); !r.empty())
        throw DaqError("the channel map does not fit " + where + " (" + str(n_counters) + " counters, " + str(ai_n) +
                       " AI, " + str(ao_n) + " AO channels): " + r);

    counter_used_ = {false, false};
    for (Signal s : {Signal::Chassis, Signal::Wheel, Signal::Road}) {
        const PositionChannel& p = *position_channel(map, s);
        if (p.kind != PositionChannel::Kind::Counter) continue;
        const auto k = static_cast<std::size_t>(p.counter.counter);
        counter_used_[k] = true;
        // count, load A, load B: the quadrature set-up writes all three.
        const int n = api_.get_n_channels(h, static_cast<unsigned>(counter_sub_[k]));
        if (n < 3)
            throw DaqError(where + ": counter subdevice " + str(counter_sub_[k]) + " (counter " + str(p.counter.counter) +
                           ", " + to_string(s) + " encoder) has " + str(n) +
                           " channels, not the 3 of an NI general-purpose counter: is this an M-series board?");
    }

    // The PFI pins the encoders come in on: the DIO subdevice with 16 channels (7 on the 6229;
    // subdevice 2 is the 32-line DIO port).
    pfi_sub_ = -1;
    if (!map.lock_subdevices) return;  // only looked up to be locked
    for (int s = api_.find_subdevice_by_type(h, COMEDI_SUBD_DIO, 0); s >= 0 && pfi_sub_ < 0;
         s = api_.find_subdevice_by_type(h, COMEDI_SUBD_DIO, static_cast<unsigned>(s + 1)))
        if (api_.get_n_channels(h, static_cast<unsigned>(s)) == kPfiChannels) pfi_sub_ = s;
    if (pfi_sub_ < 0)
        warnings_.push_back(where + " has no PFI subdevice (a DIO subdevice of 16 channels): the encoder pins "
                                    "are not locked against other processes");
}

void ComediDaq::lock_subdevices(ComediHandle h, const ChannelMap& map) {
    if (!map.lock_subdevices) {
        warnings_.push_back("subdevice locks are off (lock_subdevices false) on " + device_ +
                            ": another process can reset the counters or write the valve while this one runs, "
                            "and a second suspd is not refused. Only for a loopback test rig");
        return;
    }
    // comedi_lock makes each subdevice exclusive to this open file: a second suspd (or a manual
    // safe-output) gets EBUSY here, before it could reset a counter or write the valve.
    for (int s : {ai_sub_, ao_sub_, counter_sub_[0], counter_sub_[1], pfi_sub_}) {
        if (s < 0) continue;
        if (api_.lock(h, static_cast<unsigned>(s)) < 0) throw DaqError(detail::lock_error(device_, s, api_.last_errno()));
        locked_.push_back(s);
    }
}

void ComediDaq::check_ranges(ComediHandle h, const ChannelMap& map) {
    slots_ = make_ai_slots(map);
    const auto ai = static_cast<unsigned>(ai_sub_);
    for (int i = 0; i < slots_.count; ++i) {
        const Signal s = slots_.signal[static_cast<std::size_t>(i)];
        const AnalogInput& a = *analog_input(map, s);
        const int n = api_.get_n_ranges(h, ai, static_cast<unsigned>(a.channel));
        if (a.range >= n)
            throw DaqError(std::string(to_string(s)) + ": AI range " + str(a.range) + " does not exist on AI channel " +
                           str(a.channel) + " of board '" + board_ + "' (ranges 0.." + str(n - 1) +
                           "; 0 = +-10 V on the 6229): fix `range` in the channel map");
    }
    slots_.maxdata = api_.get_maxdata(h, ai, slots_.count > 0 ? static_cast<unsigned>(analog_input(map, slots_.signal[0])->channel) : 0u);

    const int n = api_.get_n_ranges(h, static_cast<unsigned>(ao_sub_), static_cast<unsigned>(map.valve.channel));
    if (map.valve.range >= n)
        throw DaqError("valve: AO range " + str(map.valve.range) + " does not exist on AO channel " +
                       str(map.valve.channel) + " of board '" + board_ + "' (ranges 0.." + str(n - 1) +
                       "): fix the valve's `range` in the channel map");
    ao_maxdata_ = api_.get_maxdata(h, static_cast<unsigned>(ao_sub_), static_cast<unsigned>(map.valve.channel));

    // The road servo's channel exists (check_channel_map, against the card's AO count); its range must too.
    const RoadServoChannel& r = map.road_servo;
    if (!r.enabled) return;
    const int nr = api_.get_n_ranges(h, static_cast<unsigned>(ao_sub_), static_cast<unsigned>(r.channel));
    if (r.range >= nr)
        throw DaqError("road_servo: AO range " + str(r.range) + " does not exist on AO channel " + str(r.channel) +
                       " of board '" + board_ + "' (ranges 0.." + str(nr - 1) +
                       "): fix the road servo's `range` in the channel map");
    road_maxdata_ = api_.get_maxdata(h, static_cast<unsigned>(ao_sub_), static_cast<unsigned>(r.channel));
}

void ComediDaq::load_calibration(ComediHandle h, const ChannelMap& map) {
    detail::CalibrationLookup cal(api_, h, map.device, map.calibration_file, warnings_);
    auto converter = [&](unsigned sub, unsigned chan, unsigned range, ComediDirection dir, const std::string& what,
                         Poly& out) {
        if (!cal.converter(sub, chan, range, dir, what, out))
            throw DaqError("no conversion polynomial for " + what + " of board '" + board_ + "' (neither soft nor hard "
                           "calibration). To calibrate: " + detail::soft_calibrate_advice(map.device));
    };
    for (int i = 0; i < slots_.count; ++i) {
        const auto u = static_cast<std::size_t>(i);
        const AnalogInput* a = analog_input(map, slots_.signal[u]);
        converter(static_cast<unsigned>(ai_sub_), static_cast<unsigned>(a->channel), static_cast<unsigned>(a->range),
                  ComediDirection::ToPhysical,
                  std::string("AI channel ") + str(a->channel) + " range " + str(a->range) + " (" +
                      to_string(slots_.signal[u]) + ")",
                  slots_.to_volts[u]);
    }
    converter(static_cast<unsigned>(ao_sub_), static_cast<unsigned>(map.valve.channel),
              static_cast<unsigned>(map.valve.range), ComediDirection::FromPhysical,
              "AO channel " + str(map.valve.channel) + " range " + str(map.valve.range) + " (valve)", ao_poly_);
    if (map.road_servo.enabled)
        converter(static_cast<unsigned>(ao_sub_), static_cast<unsigned>(map.road_servo.channel),
                  static_cast<unsigned>(map.road_servo.range), ComediDirection::FromPhysical,
                  "AO channel " + str(map.road_servo.channel) + " range " + str(map.road_servo.range) + " (road servo)",
                  road_poly_);
}

void ComediDaq::configure_counter(ComediHandle h, int counter, const char* signal, int pfi_a, int pfi_b) {
    const auto sub = static_cast<unsigned>(counter_sub_[static_cast<std::size_t>(counter)]);
    auto check = [&](int r, const char* call) {
        if (r < 0) {
            const int err = api_.last_errno();
            throw DaqError("configuring counter " + str(counter) + " (subdevice " + str(static_cast<int>(sub)) + ") for the " +
                           signal + " encoder: " + call + " failed: " + detail::errno_text(err) +
                           ". Is the ni_tio module loaded, and is the board an M-series?");
        }
    };
    // COMEDI.md, "Quadrature encoder on a counter (X4)", steps 1-6.
    check(api_.reset(h, sub), "comedi_reset");
    for (unsigned ch = 0; ch < 3; ++ch)  // count, load A, load B
        check(api_.data_write(h, sub, ch, 0, 0, 0), "comedi_data_write");
    for (unsigned gate = 0; gate < 2; ++gate)
        check(api_.set_gate_source(h, sub, 0, gate, NI_GPCT_DISABLED_GATE_SELECT), "comedi_set_gate_source");
    // The driver never initialises A/B/Z routing: always set it.
    const auto pfi = [](int pin) { return static_cast<unsigned>(NI_GPCT_PFI_OTHER_SELECT(pin)); };
    check(api_.set_other_source(h, sub, 0, NI_GPCT_SOURCE_ENCODER_A, pfi(pfi_a)), "comedi_set_other_source(A)");
    check(api_.set_other_source(h, sub, 0, NI_GPCT_SOURCE_ENCODER_B, pfi(pfi_b)), "comedi_set_other_source(B)");
    // No index: with INDEX_ENABLE every Z pulse reloads the count (once per drum turn).
    check(api_.set_other_source(h, sub, 0, NI_GPCT_SOURCE_ENCODER_Z, NI_GPCT_DISABLED_OTHER_SELECT),
          "comedi_set_other_source(Z)");
    const unsigned mode = NI_GPCT_COUNTING_MODE_QUADRATURE_X4_BITS | NI_GPCT_COUNTING_DIRECTION_HW_UP_DOWN_BITS;  // 0x2030000
    check(api_.set_counter_mode(h, sub, 0, mode), "comedi_set_counter_mode");
    check(api_.arm(h, sub, NI_GPCT_ARM_IMMEDIATE), "comedi_arm");
}

void ComediDaq::build_insn_list(const ChannelMap& map) {
    insns_ = {};
    std::size_t n = 0;
    // One INSN_READ per AI channel (on M-series each read selects, converts and polls).
    for (int i = 0; i < slots_.count; ++i) {
        const auto u = static_cast<std::size_t>(i);
        const AnalogInput& a = *analog_input(map, slots_.signal[u]);
        comedi_insn& in = insns_[n++];
        in.insn = INSN_READ;
        in.n = 1;
        in.data = &ai_data_[u];
        in.subdev = static_cast<unsigned>(ai_sub_);
        in.chanspec = CR_PACK(static_cast<unsigned>(a.channel), static_cast<unsigned>(a.range), aref_bits(a.aref));
    }
    // One INSN_READ of channel 0 (the count) per counter in use; lsampl data, 32 bits.
    for (std::size_t k = 0; k < 2; ++k) {
        if (!counter_used_[k]) continue;
        comedi_insn& in = insns_[n++];
        in.insn = INSN_READ;
        in.n = 1;
        in.data = &counter_data_[k];
        in.subdev = static_cast<unsigned>(counter_sub_[k]);
        in.chanspec = CR_PACK(0u, 0u, 0u);
    }
    list_.n_insns = static_cast<unsigned>(n);
    list_.insns = insns_.data();

    // The outputs of a tick with a road servo: both AO writes in one list (one ioctl), the
    // valve first, as write() alone would do it.
    out_insns_ = {};
    out_data_ = {};
    out_list_ = {0, nullptr};
    if (!map.road_servo.enabled) return;
    auto write_insn = [&](std::size_t i, int chan, int range) {
        comedi_insn& out = out_insns_[i];
        out.insn = INSN_WRITE;
        out.n = 1;
        out.data = &out_data_[i];
        out.subdev = static_cast<unsigned>(ao_sub_);
        out.chanspec = CR_PACK(static_cast<unsigned>(chan), static_cast<unsigned>(range), AREF_GROUND);
    };
    write_insn(0, map.valve.channel, map.valve.range);
    write_insn(1, map.road_servo.channel, map.road_servo.range);
    out_list_.n_insns = static_cast<unsigned>(out_insns_.size());
    out_list_.insns = out_insns_.data();
}

}  // namespace suspd::drivers
