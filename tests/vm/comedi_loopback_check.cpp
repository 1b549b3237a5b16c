// Smoke test of a real Linux Comedi device inside the VM: the comedi_test driver's AO -> AI
// loopback (an AI INSN_READ on channel N returns the raw code last written to AO channel N),
// driven through comedilib exactly as suspd's tick drives a card: ONE comedi_do_insnlist.
//
//   comedi_loopback_check [--device /dev/comedi0] [--fresh]
//
// --fresh also checks the power-on state (every loopback at maxdata/2), so only on a freshly
// loaded comedi_test. Prints one line per check and exits 0 when all pass, 1 otherwise.
#include <comedilib.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace {

int g_failures = 0;

void check(bool ok, const std::string& what) {
    std::printf("%s - %s\n", ok ? "ok" : "FAIL", what.c_str());
    if (!ok) ++g_failures;
}

constexpr unsigned kChannels = 5;  // AO/AI 0-4: four sensor signals and the valve

// comedi_test's two ranges on both subdevices: range 0 = +-10 V, range 1 = +-5 V.
void check_ranges(comedi_t* dev, int sub, const char* name) {
    const int n = comedi_get_n_ranges(dev, static_cast<unsigned>(sub), 0);
    check(n == 2, std::string(name) + ": 2 ranges (got " + std::to_string(n) + ")");
    const std::array<double, 2> half_span{10.0, 5.0};
    for (unsigned r = 0; r < 2 && static_cast<int>(r) < n; ++r) {
        const comedi_range* rg = comedi_get_range(dev, static_cast<unsigned>(sub), 0, r);
        const bool ok = rg != nullptr && rg->unit == UNIT_volt && rg->min == -half_span[r] &&
                        rg->max == half_span[r];
        char buf[128];
        std::snprintf(buf, sizeof buf, "%s range %u is [%g, %g] V", name, r,
                      rg ? rg->min : NAN, rg ? rg->max : NAN);
        check(ok, buf);
    }
}

// One list of 3 x kChannels instructions, run by the kernel in order under the device mutex:
// read AI 0-4 (the codes written last round), write AO 0-4, read AI 0-4 again (the new codes).
// Returns false when the list did not complete.
bool loopback_round(comedi_t* dev, unsigned ai, unsigned ao, const std::array<lsampl_t, kChannels>& out,
                    std::array<lsampl_t, kChannels>& before, std::array<lsampl_t, kChannels>& after) {
    std::array<comedi_insn, 3 * kChannels> insn{};
    std::array<lsampl_t, kChannels> wr = out;
    for (unsigned ch = 0; ch < kChannels; ++ch) {
        insn[ch] = comedi_insn{INSN_READ, 1, &before[ch], ai, CR_PACK(ch, 0, AREF_GROUND), {}};
        insn[kChannels + ch] = comedi_insn{INSN_WRITE, 1, &wr[ch], ao, CR_PACK(ch, 0, AREF_GROUND), {}};
        insn[2 * kChannels + ch] = comedi_insn{INSN_READ, 1, &after[ch], ai, CR_PACK(ch, 0, AREF_GROUND), {}};
    }
    comedi_insnlist list{static_cast<unsigned>(insn.size()), insn.data()};
    const int done = comedi_do_insnlist(dev, &list);
    if (done != static_cast<int>(insn.size())) {
        std::printf("comedi_do_insnlist completed %d of %zu: %s\n", done, insn.size(),
                    comedi_strerror(comedi_errno()));
        return false;
    }
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    std::string path = "/dev/comedi0";
    bool fresh = false;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--device") == 0 && i + 1 < argc) {
            path = argv[++i];
        } else if (std::strcmp(argv[i], "--fresh") == 0) {
            fresh = true;
        } else {
            std::fprintf(stderr, "usage: %s [--device PATH] [--fresh]\n", argv[0]);
            return 2;
        }
    }

    comedi_t* dev = comedi_open(path.c_str());
    if (dev == nullptr) {
        std::printf("FAIL - open %s: %s\n", path.c_str(), comedi_strerror(comedi_errno()));
        return 1;
    }
    const char* board = comedi_get_board_name(dev);
    check(board != nullptr && std::strcmp(board, "comedi_test") == 0,
          std::string("board name is comedi_test (got ") + (board ? board : "null") + ")");

    const int ai = comedi_find_subdevice_by_type(dev, COMEDI_SUBD_AI, 0);
    const int ao = comedi_find_subdevice_by_type(dev, COMEDI_SUBD_AO, 0);
    check(ai == 0 && ao == 1, "AI is subdevice 0, AO is subdevice 1 (got " + std::to_string(ai) + ", " +
                                  std::to_string(ao) + ")");
    if (ai < 0 || ao < 0) {
        comedi_close(dev);
        return 1;
    }
    const auto uai = static_cast<unsigned>(ai);
    const auto uao = static_cast<unsigned>(ao);
    check(comedi_get_n_channels(dev, uai) == 8 && comedi_get_n_channels(dev, uao) == 8,
          "8 AI and 8 AO channels");
    // 16-bit converters: maxdata = 2^16 - 1.
    const lsampl_t maxdata = comedi_get_maxdata(dev, uai, 0);
    check(maxdata == 65535 && comedi_get_maxdata(dev, uao, 0) == 65535, "maxdata is 65535 on AI and AO");
    check_ranges(dev, ai, "AI");
    check_ranges(dev, ao, "AO");

    // Rounds of codes for channels 0-4: the corners, mid-scale, and a spread of codes that
    // differ on every channel (so a channel mix-up cannot pass). Round 0's "before" is the
    // power-on state, maxdata / 2 = 32767 on every channel (comedi_test's initial loopback).
    const std::array<std::array<lsampl_t, kChannels>, 6> rounds{{
        {0, 65535, 32768, 1, 65534},
        {65535, 0, 1, 65534, 32768},
        {12345, 23456, 34567, 45678, 56789},
        {40959, 24576, 8192, 57343, 32768},  // 2.5, -2.5, -7.5, 7.5, 0 V on +-10 V (see below)
        {1000, 2000, 3000, 4000, 5000},
        {32767, 32767, 32767, 32767, 32767},  // leave the device as it came up
    }};
    std::array<lsampl_t, kChannels> prev{};
    prev.fill(maxdata / 2);
    bool all_ok = true;
    for (std::size_t r = 0; r < rounds.size(); ++r) {
        std::array<lsampl_t, kChannels> before{}, after{};
        if (!loopback_round(dev, uai, uao, rounds[r], before, after)) {
            all_ok = false;
            break;
        }
        bool ok = after == rounds[r];
        if (r > 0 || fresh) ok = ok && before == prev;
        if (!ok) {
            std::printf("round %zu: expected before/after, got:\n", r);
            for (unsigned ch = 0; ch < kChannels; ++ch)
                std::printf("  ch %u: before %u (want %u), after %u (want %u)\n", ch, before[ch], prev[ch],
                            after[ch], rounds[r][ch]);
        }
        all_ok = all_ok && ok;
        prev = rounds[r];
    }
    check(all_ok, "AI 0-4 read back AO 0-4 in one insnlist of 15 (read, write, read), " +
                      std::to_string(rounds.size()) + " rounds");

    // The loopback is raw: reading with range 1 (+-5 V) returns the same code.
    {
        lsampl_t wr = 40959, rd = 0;
        std::array<comedi_insn, 2> insn{{{INSN_WRITE, 1, &wr, uao, CR_PACK(2, 0, AREF_GROUND), {}},
                                         {INSN_READ, 1, &rd, uai, CR_PACK(2, 1, AREF_GROUND), {}}}};
        comedi_insnlist list{2, insn.data()};
        const bool done = comedi_do_insnlist(dev, &list) == 2;
        check(done && rd == 40959,
              "AI 2 read with range 1 returns the raw AO 2 code 40959 (got " + std::to_string(rd) + ")");
        wr = 32767;
        comedi_insnlist reset{1, insn.data()};
        comedi_do_insnlist(dev, &reset);
    }

    // Nominal conversion on +-10 V: code = round((v + 10) / 20 * 65535). For 2.5 V:
    // 12.5 / 20 * 65535 = 40959.375 -> 40959; back: -10 + 20 * 40959 / 65535 = 2.499809 V,
    // within half an LSB (20 / 65535 / 2 = 153 uV) of 2.5 V.
    comedi_range* r10 = comedi_get_range(dev, uao, 0, 0);
    check(comedi_from_phys(2.5, r10, maxdata) == 40959, "from_phys(2.5 V) = 40959");
    check(comedi_from_phys(0.0, r10, maxdata) == 32768, "from_phys(0 V) = 32768 (32767.5 rounds up)");
    check(std::fabs(comedi_to_phys(40959, r10, maxdata) - 2.5) <= 10.0 / 65535.0,
          "to_phys(40959) within half an LSB of 2.5 V");
    // comedilib's default out-of-range behaviour: codes 0 and maxdata convert to NaN, so a
    // rail-to-rail reading (e.g. the valve at 10 V) is NaN unless COMEDI_OOR_NUMBER is set.
    check(std::isnan(comedi_to_phys(0, r10, maxdata)) && std::isnan(comedi_to_phys(maxdata, r10, maxdata)),
          "to_phys(0) and to_phys(maxdata) are NaN by default (COMEDI_OOR_NAN)");
    comedi_set_global_oor_behavior(COMEDI_OOR_NUMBER);
    check(comedi_to_phys(0, r10, maxdata) == -10.0 && comedi_to_phys(maxdata, r10, maxdata) == 10.0,
          "with COMEDI_OOR_NUMBER: to_phys(0) = -10 V, to_phys(65535) = 10 V");

    comedi_close(dev);
    std::printf("comedi_loopback_check: %s (%d failed)\n", g_failures == 0 ? "PASS" : "FAIL", g_failures);
    return g_failures == 0 ? 0 : 1;
}
