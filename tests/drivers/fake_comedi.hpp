// A fake comedilib behind the ComediApi seam that emulates an NI PCI-6229 (COMEDI.md's
// subdevice table) and records every call, for testing ComediDaq without hardware.
// One global instance: call fake().reset() at the start of each test.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "suspd/drivers/comedi_api.hpp"

namespace suspd::test {

enum class Fn : std::uint8_t {
    Open, Close, BoardName, FindSubdevice, NChannels, NRanges, Maxdata, Reset, DataWrite, GateSource,
    OtherSource, CounterMode, Arm, InsnList, DefaultCalPath, ParseCal, Softcal, Hardcal, CleanupCal,
    Lock, Unlock,
};
// The calls that send an instruction to the card (a write, a config insn, a read list):
// everything but queries, calibration-file handling, locks, open and close.
bool is_instruction(Fn f) noexcept;
const char* to_string(Fn f) noexcept;

// One recorded call: the function and its integer arguments in order (the handle omitted).
struct Call {
    Fn fn;
    std::array<long long, 6> a{};
};

struct FakeSubdevice {
    int type = COMEDI_SUBD_UNUSED;
    int n_channels = 0;
    int n_ranges = 1;
    lsampl_t maxdata = 0;
};

struct FakeComedi {
    // --- the emulated board (reset() loads the 6229) ---
    std::string board = "pci-6229";
    std::vector<FakeSubdevice> subdevices;  // index = subdevice number
    std::array<lsampl_t, 32> ai_code{};     // what an AI INSN_READ of channel n returns
    std::array<lsampl_t, 16> counter{};     // what a counter INSN_READ of subdevice s - 11 returns

    // --- calibration ---
    bool have_calibration = true;  // false: comedi_parse_calibration_file returns NULL
    bool softcal_has_ao = true;    // false: the file lacks the AO channel
    bool hardcal_fails = false;    // true: comedi_get_hardcal_converter fails too
    drivers::Poly ai_softcal{};    // the known cubic (raw -> V)
    drivers::Poly ao_softcal{};    // V -> raw
    drivers::Poly ai_hardcal{};    // nominal: -10 V + 20 V * raw / 65535
    drivers::Poly ao_hardcal{};    // nominal inverse

    // --- error injection ---
    int open_errno = 0;        // != 0: comedi_open fails with this errno
    int insn_errno = 0;        // != 0: comedi_do_insnlist fails (-1) with this errno
    int insn_short = -1;       // >= 0: comedi_do_insnlist completes only this many
    int write_errno = 0;       // != 0: an AO write (comedi_data_write, or an INSN_WRITE in a list) fails
    Fn fail_fn = Fn::Open;     // with fail_errno != 0: this counter set-up call fails
    int fail_errno = 0;
    int lock_errno = 0;        // != 0: comedi_lock fails with this errno

    // --- locks (comedi_lock), per subdevice ---
    std::array<bool, 16> locked{};        // by this (fake) open file; comedi_close releases them
    std::array<bool, 16> locked_other{};  // by another process: lock -> EBUSY, instructions -> EACCES

    // --- what happened ---
    std::vector<Call> log;     // capacity reserved by reset(); never grows (no allocation in calls)
    std::size_t dropped = 0;   // calls not logged because the log was full
    int errno_value = 0;       // what last_errno() returns
    std::array<comedi_insn, 16> last_list{};  // the last instruction list, copied
    std::array<lsampl_t, 16> last_list_data{};  // data[0] of each of its instructions as it was sent
    unsigned last_list_n = 0;
    std::array<lsampl_t, 4> ao_value{};     // what each AO channel was last written (either way)
    std::array<unsigned, 4> ao_write_count{};  // how many writes each AO channel got
    bool is_open = false;

    void reset();
    void record(Fn fn, std::initializer_list<long long> args) noexcept;
    std::size_t count(Fn fn) const noexcept;
    std::vector<Call> calls(Fn fn) const;
    // data_write calls on the AO subdevice (1), in order.
    std::vector<Call> ao_writes() const;
    // The calls' functions, in order.
    std::vector<Fn> sequence() const;
};

FakeComedi& fake();
drivers::ComediApi fake_comedi_api() noexcept;

}  // namespace suspd::test
