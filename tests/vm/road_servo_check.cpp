// The road servo's AO channel on a real Linux Comedi device inside the VM (issue 12): suspd's
// own ComediDaq opens comedi_test with the valve on AO 0 and the road servo on AO 1 (the
// 6229's second AO channel), and every write_outputs() is read back through comedi_test's
// loopback (an AI INSN_READ on channel N returns the code last written to AO N).
//
//   road_servo_check [--device /dev/comedi0]
//
// The map reads the loopbacks with suspd's own read(): the chassis position on AI 0 sees the
// valve, the road position on AI 1 sees the servo command (as the bench's road sensor sees the
// plate), so the readback goes through the same locked instruction list as a tick. Before
// open() and after close() a second open file of the device presets and reads the AO codes
// (AI loopback and AO INSN_READ readback, which comedi_test also implements). Prints one line
// per check and exits 0 when all pass, 1 otherwise.
#include <comedilib.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <limits>
#include <string>

#include "suspd/drivers/ai_layout.hpp"
#include "suspd/drivers/comedi_daq.hpp"

using namespace suspd::drivers;

namespace {

int g_failures = 0;

void check(bool ok, const std::string& what) {
    std::printf("%s - %s\n", ok ? "ok" : "FAIL", what.c_str());
    if (!ok) ++g_failures;
}

constexpr unsigned kValveCh = 0, kRoadCh = 1;  // AO channels, and the AI channels that loop them back
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// comedi_test's range 0 (+-10 V, 16 bit): one LSB is 20 / 65535 V = 305 uV.
constexpr double kVMin = -10.0, kVMax = 10.0, kMaxdata = 65535.0;
constexpr double kLsb = (kVMax - kVMin) / kMaxdata;

// The nominal code of a voltage, worked out here independently of suspd. The voltages used
// below are never a rounding tie ((v + 10) * 3276.75 never ends in .5).
lsampl_t nominal_code(double v) {
    return static_cast<lsampl_t>(std::nearbyint((v - kVMin) / (kVMax - kVMin) * kMaxdata));
}

// The servo: 100 V/m, 1 V at rest (not comedi_test's power-on 0 V, so the rest code is
// visibly written), 0.04 m of stroke: 1 +- 4 V.
constexpr double kVoltsPerM = 100.0, kOffsetV = 1.0, kStroke = 0.04;
constexpr double kSafeV = 2.0;  // the valve's safe voltage (code 39321)

ChannelMap vm_map(const std::string& device) {
    ChannelMap m;
    m.device = device;
    m.board = "comedi_test";
    m.calibration_file = "";  // none for comedi_test: the nominal conversion, with a warning
    m.lock_subdevices = true;
    auto analog = [](int ch) {
        PositionChannel p;
        p.kind = PositionChannel::Kind::Analog;
        p.analog = AnalogInput{ch, 0, Aref::Ground, 1.0, 0.0};  // single-ended: comedi_test has 8 AI
        return p;
    };
    m.chassis = analog(static_cast<int>(kValveCh));
    m.wheel = analog(6);
    m.road = analog(static_cast<int>(kRoadCh));
    m.accel = AnalogInput{7, 0, Aref::Ground, 1.0, 0.0};
    m.valve = ValveChannel{static_cast<int>(kValveCh), 0, 0.0, 10.0, kSafeV, 5.0, 0.0};
    m.road_servo.enabled = true;
    m.road_servo.channel = static_cast<int>(kRoadCh);
    m.road_servo.range = 0;
    m.road_servo.volts_per_m = kVoltsPerM;
    m.road_servo.offset_v = kOffsetV;
    m.road_servo.stroke_m = kStroke;
    return m;
}

// A code's voltage against the expected one: the exact nominal code, and within half an LSB.
double g_worst_v = 0.0;
void check_volts(const std::string& what, lsampl_t code, double volts, double want_v) {
    const double err = std::fabs(volts - want_v);
    if (err > g_worst_v) g_worst_v = err;
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s: code %u (want %u), %.6f V (want %.6f V, error %.1f uV <= %.1f uV)",
                  what.c_str(), code, nominal_code(want_v), volts, want_v, err * 1e6, kLsb / 2 * 1e6);
    check(code == nominal_code(want_v) && err <= kLsb / 2 + 1e-9, buf);
}

// One instruction on the second open file (the "other process"): the code, or -errno.
long probe(comedi_t* dev, unsigned insn, unsigned sub, unsigned ch, lsampl_t value = 0) {
    lsampl_t data = value;
    comedi_insn in{insn, 1, &data, sub, CR_PACK(ch, 0, AREF_GROUND), {}};
    if (comedi_do_insn(dev, &in) < 0) return -static_cast<long>(comedi_errno());
    return static_cast<long>(data);
}

}  // namespace

int main(int argc, char** argv) {
    std::string path = "/dev/comedi0";
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--device") == 0 && i + 1 < argc) {
            path = argv[++i];
        } else {
            std::fprintf(stderr, "usage: %s [--device PATH]\n", argv[0]);
            return 2;
        }
    }
    comedi_t* other = comedi_open(path.c_str());
    if (other == nullptr) {
        std::printf("FAIL - open %s: %s\n", path.c_str(), comedi_strerror(comedi_errno()));
        return 1;
    }
    const unsigned ai = 0, ao = 1;  // comedi_test's subdevices

    // Preset both AO channels away from anything open() writes: -7 V on the road, 9 V on the valve.
    const lsampl_t pre_road = nominal_code(-7.0), pre_valve = nominal_code(9.0);
    check(probe(other, INSN_WRITE, ao, kRoadCh, pre_road) >= 0 &&
              probe(other, INSN_WRITE, ao, kValveCh, pre_valve) >= 0 && probe(other, INSN_READ, ai, kRoadCh) == pre_road,
          "preset AO 1 to code " + std::to_string(pre_road) + " (-7 V) and AO 0 to " + std::to_string(pre_valve) +
              " (9 V)");

    const ChannelMap map = vm_map(path);
    ComediDaq daq(real_comedi_api(), 200.0);
    try {
        daq.open(map);
    } catch (const DaqError& e) {
        std::printf("FAIL - ComediDaq::open: %s\n", e.what());
        comedi_close(other);
        return 1;
    }
    for (const std::string& w : daq.warnings()) std::printf("warning (expected in the VM): %s\n", w.c_str());
    check(daq.has_road_servo(), "open() wired the road servo on AO 1");
    const AiSlots& slots = daq.ai_slots();
    const int valve_slot = slot_of(slots, Signal::Chassis), road_slot = slot_of(slots, Signal::Road);
    check(valve_slot >= 0 && road_slot >= 0 && slots.count == 4, "4 AI slots: AI 0 reads the valve, AI 1 the road");

    // Reads both loopbacks through suspd's read() and checks them against the expected volts.
    auto read_back = [&](const std::string& what, double want_valve, double want_road) {
        RawInputs in{};
        const Status st = daq.read(in);
        check(st == Status::Ok, what + ": read() is Ok (got " + to_string(st) + ")");
        if (st != Status::Ok) return;
        const auto v = static_cast<std::size_t>(valve_slot), r = static_cast<std::size_t>(road_slot);
        check_volts(what + ", valve AO 0", in.ai[v], slots.to_volts[v].eval(in.ai[v]), want_valve);
        check_volts(what + ", road AO 1", in.ai[r], slots.to_volts[r].eval(in.ai[r]), want_road);
    };
    read_back("after open()", kSafeV, kOffsetV);  // the safe voltage, then the road's rest code
    check(probe(other, INSN_READ, ao, kRoadCh) == -EACCES,
          "while open, another open file's AO read is refused with EACCES (ComediDaq holds the locks)");

    // write_outputs(valve V, road m) -> expected (valve V, road V = 1 V + 100 V/m * clamped m).
    struct Step {
        const char* what;
        double valve, road_m, want_valve, want_road_m;
        bool road_clamped, valve_clamped;
    };
    const Step steps[] = {
        {"rest (0 m)", 6.0, 0.0, 6.0, 0.0, false, false},
        {"+stroke/2 (+0.02 m)", 7.5, kStroke / 2, 7.5, kStroke / 2, false, false},
        {"-stroke/2 (-0.02 m)", 2.5, -kStroke / 2, 2.5, -kStroke / 2, false, false},
        {"beyond +stroke (+0.1 m, clamped)", 9.0, 0.1, 9.0, kStroke, true, false},
        {"beyond -stroke (-0.1 m, clamped)", 3.0, -0.1, 3.0, -kStroke, true, false},
        {"NaN road (holds -0.04 m)", 6.0, kNaN, 6.0, -kStroke, false, false},
        {"NaN valve (safe), +0.01 m", kNaN, 0.01, kSafeV, 0.01, false, false},
        {"valve beyond its range (12 V -> 10 V), +0.015 m", 12.0, 0.015, 10.0, 0.015, false, true},
    };
    for (const Step& s : steps) {
        const Status st = daq.write_outputs(s.valve, s.road_m);
        check(st == Status::Ok, std::string(s.what) + ": write_outputs is Ok (got " + to_string(st) + ")");
        check(daq.last_road() == s.want_road_m && daq.road_stage().clamped() == s.road_clamped &&
                  daq.valve_clamped() == s.valve_clamped,
              std::string(s.what) + ": last_road() " + std::to_string(daq.last_road()) + " m, road clamped " +
                  (daq.road_stage().clamped() ? "yes" : "no") + ", valve clamped " +
                  (daq.valve_clamped() ? "yes" : "no"));
        read_back(s.what, s.want_valve, kOffsetV + kVoltsPerM * s.want_road_m);
    }

    // close(): the valve goes safe, the road stays where the loop left it (no jump home).
    const double last_road_v = kOffsetV + kVoltsPerM * steps[std::size(steps) - 1].want_road_m;
    daq.close();
    const long road_ai = probe(other, INSN_READ, ai, kRoadCh), road_ao = probe(other, INSN_READ, ao, kRoadCh);
    const long valve_ai = probe(other, INSN_READ, ai, kValveCh);
    check(road_ai == nominal_code(last_road_v) && road_ao == road_ai,
          "after close(): AO 1 still holds the last road code " + std::to_string(nominal_code(last_road_v)) + " (" +
              std::to_string(last_road_v) + " V; AI 1 loopback " + std::to_string(road_ai) + ", AO 1 readback " +
              std::to_string(road_ao) + "), not the rest code " + std::to_string(nominal_code(kOffsetV)));
    check(valve_ai == nominal_code(kSafeV),
          "after close(): AO 0 holds the safe code " + std::to_string(nominal_code(kSafeV)) + " (got " +
              std::to_string(valve_ai) + "); the locks are released");

    // Leave comedi_test as it comes up (0 V everywhere), for whatever runs next.
    (void)probe(other, INSN_WRITE, ao, kValveCh, 32767);
    (void)probe(other, INSN_WRITE, ao, kRoadCh, 32767);
    comedi_close(other);
    std::printf("road_servo_check: worst readback error %.1f uV (half an LSB: %.1f uV)\n", g_worst_v * 1e6,
                kLsb / 2 * 1e6);
    std::printf("road_servo_check: %s (%d failed)\n", g_failures == 0 ? "PASS" : "FAIL", g_failures);
    return g_failures == 0 ? 0 : 1;
}
