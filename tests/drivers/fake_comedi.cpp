#include "fake_comedi.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace suspd::test {
namespace {

using drivers::ComediCalibration;
using drivers::ComediDirection;
using drivers::ComediHandle;
using drivers::Poly;

FakeComedi g_fake;
int g_calibration_token = 0;  // parse_calibration_file hands out its address

constexpr int kAiSub = 0, kAoSub = 1;

long long ll(unsigned v) { return static_cast<long long>(v); }

bool valid(ComediHandle h) noexcept { return h == &g_fake && g_fake.is_open; }

const FakeSubdevice* sub(unsigned s) noexcept {
    return s < g_fake.subdevices.size() ? &g_fake.subdevices[s] : nullptr;
}

int fail(int err) noexcept {
    g_fake.errno_value = err;
    return -1;
}

// The kernel refuses an instruction on a subdevice another open file has locked.
bool foreign_lock(unsigned s) noexcept { return s < g_fake.locked_other.size() && g_fake.locked_other[s]; }

// A counter set-up call: fails when told to.
int config_result(Fn fn, unsigned s) noexcept {
    const FakeSubdevice* d = sub(s);
    if (d == nullptr || d->type != COMEDI_SUBD_COUNTER) return fail(EINVAL);
    if (foreign_lock(s)) return fail(EACCES);
    if (g_fake.fail_errno != 0 && g_fake.fail_fn == fn) return fail(g_fake.fail_errno);
    return 0;
}

ComediHandle f_open(const char* path) {
    g_fake.record(Fn::Open, {});
    (void)path;
    if (g_fake.open_errno != 0) {
        g_fake.errno_value = g_fake.open_errno;
        return nullptr;
    }
    g_fake.is_open = true;
    return &g_fake;
}
int f_close(ComediHandle h) {
    g_fake.record(Fn::Close, {});
    if (!valid(h)) return fail(EBADF);
    g_fake.is_open = false;
    g_fake.locked = {};  // comedi_close releases this file's locks
    return 0;
}
int f_lock(ComediHandle h, unsigned s) {
    g_fake.record(Fn::Lock, {ll(s)});
    if (!valid(h)) return fail(EBADF);
    if (sub(s) == nullptr || s >= g_fake.locked.size()) return fail(EINVAL);
    if (g_fake.locked[s] || g_fake.locked_other[s]) return fail(EBUSY);  // the kernel: busy or locked
    if (g_fake.lock_errno != 0) return fail(g_fake.lock_errno);
    g_fake.locked[s] = true;
    return 0;
}
int f_unlock(ComediHandle h, unsigned s) {
    g_fake.record(Fn::Unlock, {ll(s)});
    if (!valid(h)) return fail(EBADF);
    if (sub(s) == nullptr || s >= g_fake.locked.size()) return fail(EINVAL);
    if (g_fake.locked_other[s]) return fail(EACCES);
    g_fake.locked[s] = false;
    return 0;
}
int f_errno() { return g_fake.errno_value; }
const char* f_board(ComediHandle h) {
    g_fake.record(Fn::BoardName, {});
    return valid(h) ? g_fake.board.c_str() : nullptr;
}
int f_find(ComediHandle h, int type, unsigned start) {
    g_fake.record(Fn::FindSubdevice, {type, ll(start)});
    if (!valid(h)) return fail(EBADF);
    for (std::size_t i = start; i < g_fake.subdevices.size(); ++i)
        if (g_fake.subdevices[i].type == type) return static_cast<int>(i);
    return fail(ENODEV);
}
int f_nchan(ComediHandle h, unsigned s) {
    g_fake.record(Fn::NChannels, {ll(s)});
    const FakeSubdevice* d = sub(s);
    return (valid(h) && d != nullptr) ? d->n_channels : fail(EINVAL);
}
int f_nranges(ComediHandle h, unsigned s, unsigned chan) {
    g_fake.record(Fn::NRanges, {ll(s), ll(chan)});
    const FakeSubdevice* d = sub(s);
    return (valid(h) && d != nullptr && static_cast<int>(chan) < d->n_channels) ? d->n_ranges : fail(EINVAL);
}
lsampl_t f_maxdata(ComediHandle h, unsigned s, unsigned chan) {
    g_fake.record(Fn::Maxdata, {ll(s), ll(chan)});
    const FakeSubdevice* d = sub(s);
    return (valid(h) && d != nullptr) ? d->maxdata : 0;
}
int f_reset(ComediHandle h, unsigned s) {
    g_fake.record(Fn::Reset, {ll(s)});
    return valid(h) ? config_result(Fn::Reset, s) : fail(EBADF);
}
int f_write(ComediHandle h, unsigned s, unsigned chan, unsigned range, unsigned aref, lsampl_t data) {
    g_fake.record(Fn::DataWrite, {ll(s), ll(chan), ll(range), ll(aref), ll(data)});
    if (!valid(h)) return fail(EBADF);
    const FakeSubdevice* d = sub(s);
    if (d == nullptr || static_cast<int>(chan) >= d->n_channels || data > d->maxdata) return fail(EINVAL);
    if (foreign_lock(s)) return fail(EACCES);
    if (static_cast<int>(s) == kAoSub && g_fake.write_errno != 0) return fail(g_fake.write_errno);
    if (d->type == COMEDI_SUBD_COUNTER) return config_result(Fn::DataWrite, s) < 0 ? -1 : 1;
    if (static_cast<int>(s) == kAoSub && chan < g_fake.ao_value.size()) {
        g_fake.ao_value[chan] = data;
        ++g_fake.ao_write_count[chan];
    }
    return 1;
}
int f_gate(ComediHandle h, unsigned s, unsigned chan, unsigned gate, unsigned source) {
    g_fake.record(Fn::GateSource, {ll(s), ll(chan), ll(gate), ll(source)});
    return valid(h) ? config_result(Fn::GateSource, s) : fail(EBADF);
}
int f_other(ComediHandle h, unsigned s, unsigned chan, unsigned other, unsigned source) {
    g_fake.record(Fn::OtherSource, {ll(s), ll(chan), ll(other), ll(source)});
    return valid(h) ? config_result(Fn::OtherSource, s) : fail(EBADF);
}
int f_mode(ComediHandle h, unsigned s, unsigned chan, unsigned mode) {
    g_fake.record(Fn::CounterMode, {ll(s), ll(chan), ll(mode)});
    return valid(h) ? config_result(Fn::CounterMode, s) : fail(EBADF);
}
int f_arm(ComediHandle h, unsigned s, unsigned source) {
    g_fake.record(Fn::Arm, {ll(s), ll(source)});
    return valid(h) ? config_result(Fn::Arm, s) : fail(EBADF);
}
int f_insnlist(ComediHandle h, comedi_insnlist* list) {
    g_fake.record(Fn::InsnList, {ll(list->n_insns)});
    if (!valid(h)) return fail(EBADF);
    g_fake.last_list_n = list->n_insns;
    for (unsigned i = 0; i < list->n_insns && i < g_fake.last_list.size(); ++i) {
        g_fake.last_list[i] = list->insns[i];
        g_fake.last_list_data[i] = list->insns[i].data != nullptr ? list->insns[i].data[0] : 0;
    }
    if (g_fake.insn_errno != 0) return fail(g_fake.insn_errno);
    const unsigned done = g_fake.insn_short >= 0 ? static_cast<unsigned>(g_fake.insn_short) : list->n_insns;
    for (unsigned i = 0; i < done && i < list->n_insns; ++i) {
        const comedi_insn& in = list->insns[i];
        const FakeSubdevice* d = sub(in.subdev);
        if (d == nullptr || in.n != 1) return fail(EINVAL);
        if (foreign_lock(in.subdev)) return fail(EACCES);
        const unsigned chan = CR_CHAN(in.chanspec);
        if (in.insn == INSN_WRITE) {  // an AO channel, as comedi_data_write would do it
            if (d->type != COMEDI_SUBD_AO || static_cast<int>(chan) >= d->n_channels || in.data[0] > d->maxdata)
                return fail(EINVAL);
            if (g_fake.write_errno != 0) return fail(g_fake.write_errno);
            if (chan < g_fake.ao_value.size()) {
                g_fake.ao_value[chan] = in.data[0];
                ++g_fake.ao_write_count[chan];
            }
            continue;
        }
        if (in.insn != INSN_READ) return fail(EINVAL);
        if (d->type == COMEDI_SUBD_AI && chan < g_fake.ai_code.size()) in.data[0] = g_fake.ai_code[chan];
        else if (d->type == COMEDI_SUBD_COUNTER && in.subdev >= 11 && in.subdev - 11 < g_fake.counter.size())
            in.data[0] = g_fake.counter[in.subdev - 11];
        else return fail(EINVAL);
    }
    return static_cast<int>(done);
}
char* f_default_path(ComediHandle h) {
    g_fake.record(Fn::DefaultCalPath, {});
    if (!valid(h)) return nullptr;
    const char p[] = "/var/lib/comedi/calibrations/ni_pcimio_pci-6229_comedi0";
    char* out = static_cast<char*>(std::malloc(sizeof p));
    if (out != nullptr) std::memcpy(out, p, sizeof p);
    return out;
}
ComediCalibration* f_parse(const char* path) {
    g_fake.record(Fn::ParseCal, {});
    if (!g_fake.have_calibration || path == nullptr || path[0] == '\0') return nullptr;
    return reinterpret_cast<ComediCalibration*>(&g_calibration_token);
}
int f_softcal(unsigned s, unsigned chan, unsigned range, ComediDirection dir, const ComediCalibration* cal,
              Poly* out) {
    g_fake.record(Fn::Softcal, {ll(s), ll(chan), ll(range), dir == ComediDirection::ToPhysical ? 0 : 1});
    if (cal != reinterpret_cast<const ComediCalibration*>(&g_calibration_token)) return -1;
    if (static_cast<int>(s) == kAiSub && dir == ComediDirection::ToPhysical) {
        *out = g_fake.ai_softcal;
        return 0;
    }
    if (static_cast<int>(s) == kAoSub && dir == ComediDirection::FromPhysical && g_fake.softcal_has_ao) {
        *out = g_fake.ao_softcal;
        return 0;
    }
    return -1;
}
int f_hardcal(ComediHandle h, unsigned s, unsigned chan, unsigned range, ComediDirection dir, Poly* out) {
    g_fake.record(Fn::Hardcal, {ll(s), ll(chan), ll(range), dir == ComediDirection::ToPhysical ? 0 : 1});
    if (!valid(h) || g_fake.hardcal_fails) return -1;
    if (static_cast<int>(s) == kAiSub && dir == ComediDirection::ToPhysical) *out = g_fake.ai_hardcal;
    else if (static_cast<int>(s) == kAoSub && dir == ComediDirection::FromPhysical) *out = g_fake.ao_hardcal;
    else return -1;
    return 0;
}
void f_cleanup(ComediCalibration* cal) {
    g_fake.record(Fn::CleanupCal, {});
    (void)cal;
}

}  // namespace

const char* to_string(Fn f) noexcept {
    switch (f) {
        case Fn::Open: return "open";
        case Fn::Close: return "close";
        case Fn::BoardName: return "get_board_name";
        case Fn::FindSubdevice: return "find_subdevice_by_type";
        case Fn::NChannels: return "get_n_channels";
        case Fn::NRanges: return "get_n_ranges";
        case Fn::Maxdata: return "get_maxdata";
        case Fn::Reset: return "reset";
        case Fn::DataWrite: return "data_write";
        case Fn::GateSource: return "set_gate_source";
        case Fn::OtherSource: return "set_other_source";
        case Fn::CounterMode: return "set_counter_mode";
        case Fn::Arm: return "arm";
        case Fn::InsnList: return "do_insnlist";
        case Fn::DefaultCalPath: return "get_default_calibration_path";
        case Fn::ParseCal: return "parse_calibration_file";
        case Fn::Softcal: return "get_softcal_converter";
        case Fn::Hardcal: return "get_hardcal_converter";
        case Fn::CleanupCal: return "cleanup_calibration";
        case Fn::Lock: return "lock";
        case Fn::Unlock: return "unlock";
    }
    return "?";
}

bool is_instruction(Fn f) noexcept {
    switch (f) {
        case Fn::Reset:
        case Fn::DataWrite:
        case Fn::GateSource:
        case Fn::OtherSource:
        case Fn::CounterMode:
        case Fn::Arm:
        case Fn::InsnList: return true;
        default: return false;
    }
}

void FakeComedi::reset() {
    *this = FakeComedi{};
    // COMEDI.md's ni_pcimio table for the PCI-6229 (unneeded subdevices as DIO/unused placeholders).
    subdevices.assign(14, FakeSubdevice{});
    subdevices[0] = {COMEDI_SUBD_AI, 32, 4, 65535};
    subdevices[1] = {COMEDI_SUBD_AO, 4, 1, 65535};
    subdevices[2] = {COMEDI_SUBD_DIO, 32, 1, 1};
    subdevices[7] = {COMEDI_SUBD_DIO, 16, 1, 1};  // PFI
    subdevices[11] = {COMEDI_SUBD_COUNTER, 3, 1, 0xFFFFFFFFu};
    subdevices[12] = {COMEDI_SUBD_COUNTER, 3, 1, 0xFFFFFFFFu};
    // A known cubic in (raw - 32768) for every AI channel, and a linear AO inverse.
    ai_softcal.c = {0.01, 3.05e-4, 1.0e-10, 2.0e-15};
    ai_softcal.origin = 32768.0;
    ai_softcal.order = 3;
    ao_softcal.c = {32768.0, 3276.8, 0.0, 0.0};
    ao_softcal.origin = 0.0;
    ao_softcal.order = 1;
    ai_hardcal.c = {-10.0, 20.0 / 65535.0, 0.0, 0.0};
    ai_hardcal.order = 1;
    ao_hardcal.c = {32767.5, 65535.0 / 20.0, 0.0, 0.0};
    ao_hardcal.order = 1;
    log.reserve(8192);
}

void FakeComedi::record(Fn fn, std::initializer_list<long long> args) noexcept {
    if (log.size() == log.capacity()) {
        ++dropped;
        return;
    }
    Call c{fn, {}};
    std::size_t i = 0;
    for (long long v : args)
        if (i < c.a.size()) c.a[i++] = v;
    log.push_back(c);
}

std::size_t FakeComedi::count(Fn fn) const noexcept {
    std::size_t n = 0;
    for (const Call& c : log) n += c.fn == fn ? 1 : 0;
    return n;
}

std::vector<Call> FakeComedi::calls(Fn fn) const {
    std::vector<Call> out;
    for (const Call& c : log)
        if (c.fn == fn) out.push_back(c);
    return out;
}

std::vector<Call> FakeComedi::ao_writes() const {
    std::vector<Call> out;
    for (const Call& c : log)
        if (c.fn == Fn::DataWrite && c.a[0] == kAoSub) out.push_back(c);
    return out;
}

std::vector<Fn> FakeComedi::sequence() const {
    std::vector<Fn> out;
    for (const Call& c : log) out.push_back(c.fn);
    return out;
}

FakeComedi& fake() { return g_fake; }

drivers::ComediApi fake_comedi_api() noexcept {
    drivers::ComediApi a{};
    a.open = f_open;
    a.close = f_close;
    a.last_errno = f_errno;
    a.get_board_name = f_board;
    a.find_subdevice_by_type = f_find;
    a.get_n_channels = f_nchan;
    a.get_n_ranges = f_nranges;
    a.get_maxdata = f_maxdata;
    a.lock = f_lock;
    a.unlock = f_unlock;
    a.reset = f_reset;
    a.data_write = f_write;
    a.set_gate_source = f_gate;
    a.set_other_source = f_other;
    a.set_counter_mode = f_mode;
    a.arm = f_arm;
    a.do_insnlist = f_insnlist;
    a.get_default_calibration_path = f_default_path;
    a.parse_calibration_file = f_parse;
    a.get_softcal_converter = f_softcal;
    a.get_hardcal_converter = f_hardcal;
    a.cleanup_calibration = f_cleanup;
    return a;
}

}  // namespace suspd::test
