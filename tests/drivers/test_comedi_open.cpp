// ComediDaq::open against the fake 6229: counter set-up order, calibration, every error path.
#include <catch2/catch.hpp>

#include <cerrno>
#include <string>
#include <vector>

#include "bench_map.hpp"
#include "fake_comedi.hpp"
#include "suspd/drivers/comedi_daq.hpp"
#include "suspd/drivers/units.hpp"

using namespace suspd::drivers;
using suspd::test::Call;
using suspd::test::fake;
using suspd::test::Fn;
using Catch::Matchers::Contains;

namespace {

// The calls of one counter subdevice's set-up, as "fn(args)" strings, in order.
std::vector<std::string> counter_setup(int sub) {
    std::vector<std::string> out;
    for (const Call& c : fake().log) {
        if (c.a[0] != sub) continue;
        auto s = [&](int n) {
            std::string r = to_string(c.fn);
            r += '(';
            for (int i = 0; i < n; ++i) {
                if (i > 0) r += ',';
                r += std::to_string(c.a[static_cast<std::size_t>(i)]);
            }
            r += ')';
            return r;
        };
        switch (c.fn) {
            case Fn::Reset: out.push_back(s(1)); break;
            case Fn::DataWrite: out.push_back(s(5)); break;
            case Fn::GateSource: out.push_back(s(4)); break;
            case Fn::OtherSource: out.push_back(s(4)); break;
            case Fn::CounterMode: out.push_back(s(3)); break;
            case Fn::Arm: out.push_back(s(2)); break;
            default: break;
        }
    }
    return out;
}

// open() must fail with a DaqError whose message contains every fragment, and touch no output.
void require_open_fails(const ChannelMap& m, std::initializer_list<const char*> fragments) {
    ComediDaq daq(suspd::test::fake_comedi_api());
    std::string msg;
    try {
        daq.open(m);
    } catch (const DaqError& e) {
        msg = e.what();
    }
    INFO("message: " << msg);
    REQUIRE_FALSE(msg.empty());
    for (const char* f : fragments) CHECK_THAT(msg, Contains(f));
    CHECK_FALSE(daq.is_open());
    CHECK(fake().ao_writes().empty());
    CHECK_FALSE(fake().is_open);  // the device was closed again
}

}  // namespace

TEST_CASE("open configures both counters for X4 quadrature in COMEDI.md's order", "[comedi]") {
    fake().reset();
    ComediDaq daq(suspd::test::fake_comedi_api());
    daq.open(suspd::test::bench_map());
    REQUIRE(daq.is_open());
    CHECK(daq.board_name() == "pci-6229");

    // Counter 0 = subdevice 11 (the first COUNTER), pins A PFI8 -> 8+1 = 9, B PFI10 -> 10+0xb = 21,
    // no index: Z DISABLED_OTHER_SELECT 0x8000 = 32768 and the plain mode 0x2030000 = 33751040
    // (never INDEX_ENABLE). Gates disabled = 0x8000 = 32768; ARM_IMMEDIATE = 0.
    const std::vector<std::string> c0{
        "reset(11)",
        "data_write(11,0,0,0,0)", "data_write(11,1,0,0,0)", "data_write(11,2,0,0,0)",
        "set_gate_source(11,0,0,32768)", "set_gate_source(11,0,1,32768)",
        "set_other_source(11,0,0,9)", "set_other_source(11,0,1,21)", "set_other_source(11,0,2,32768)",
        "set_counter_mode(11,0,33751040)",
        "arm(11,0)"};
    CHECK(counter_setup(11) == c0);
    // Counter 1 = subdevice 12, found by searching from 11 + 1: A PFI3 -> 4, B PFI11 -> 22,
    // no index -> Z DISABLED_OTHER_SELECT 0x8000 and the plain mode 0x2030000 = 33751040.
    const std::vector<std::string> c1{
        "reset(12)",
        "data_write(12,0,0,0,0)", "data_write(12,1,0,0,0)", "data_write(12,2,0,0,0)",
        "set_gate_source(12,0,0,32768)", "set_gate_source(12,0,1,32768)",
        "set_other_source(12,0,0,4)", "set_other_source(12,0,1,22)", "set_other_source(12,0,2,32768)",
        "set_counter_mode(12,0,33751040)",
        "arm(12,0)"};
    CHECK(counter_setup(12) == c1);
    const auto finds = fake().calls(Fn::FindSubdevice);
    bool searched_from_12 = false;
    for (const Call& c : finds) searched_from_12 |= (c.a[0] == COMEDI_SUBD_COUNTER && c.a[1] == 12);
    CHECK(searched_from_12);

    // The safe voltage is written once, last: AO polynomial 32768 + 3276.8 * 5 V = 49152.
    const auto ao = fake().ao_writes();
    REQUIRE(ao.size() == 1);
    CHECK(ao[0].a[1] == 0);       // AO channel 0
    CHECK(ao[0].a[4] == 49152);
    CHECK(fake().log.back().fn == Fn::DataWrite);
    CHECK(daq.last_written() == 5.0);
}

TEST_CASE("soft calibration: the file's cubic reaches Units, the AO polynomial the valve", "[comedi]") {
    fake().reset();
    ComediDaq daq(suspd::test::fake_comedi_api());
    const ChannelMap m = suspd::test::bench_map();
    daq.open(m);
    CHECK(daq.warnings().empty());
    CHECK(fake().count(Fn::Hardcal) == 0);
    CHECK(fake().count(Fn::CleanupCal) == 1);
    const AiSlots& s = daq.ai_slots();
    REQUIRE(s.count == 2);
    CHECK(s.maxdata == 65535u);

    // The fake's cubic: v = 0.01 + 3.05e-4 d + 1e-10 d^2 + 2e-15 d^3, d = raw - 32768.
    // Accel code 42768: d = 1e4 -> 0.01 + 3.05 + 0.01 + 0.002 = 3.072 V -> 3.072 / 0.10194 = 30.1354 m/s^2.
    // Road code 32768: d = 0 -> 0.01 V -> 0.01 m/V * 0.01 V = 1e-4 m.
    fake().ai_code[1] = 42768;  // accel on AI 1
    fake().ai_code[0] = 32768;  // road on AI 0
    RawInputs raw;
    REQUIRE(daq.read(raw) == Status::Ok);
    Units u(m, s);
    const Engineering e = u.convert(raw);
    CHECK(e.volts[1] == Approx(3.072));
    CHECK(e.acc == Approx(3.072 / suspd::test::kBenchAccelSensitivity));
    CHECK(e.acc == Approx(30.1354).epsilon(1e-5));
    CHECK(e.x_road == Approx(1.0e-4));

    // AO: code = 32768 + 3276.8 v. 5 V -> 49152; 12 V clamps to 10 V -> 65536 -> maxdata 65535;
    // -3 V clamps to 0 V -> 32768.
    CHECK(daq.valve_code(5.0) == 49152u);
    REQUIRE(daq.write(5.0) == Status::Ok);
    CHECK(fake().ao_writes().back().a[4] == 49152);
    REQUIRE(daq.write(12.0) == Status::Ok);
    CHECK(fake().ao_writes().back().a[4] == 65535);
    CHECK(daq.last_written() == 10.0);
    REQUIRE(daq.write(-3.0) == Status::Ok);
    CHECK(fake().ao_writes().back().a[4] == 32768);
    CHECK(daq.last_written() == 0.0);
}

TEST_CASE("without a calibration file: nominal conversion and a warning naming comedi_soft_calibrate", "[comedi]") {
    fake().reset();
    fake().have_calibration = false;
    ComediDaq daq(suspd::test::fake_comedi_api());
    daq.open(suspd::test::bench_map());
    REQUIRE(daq.warnings().size() == 1);
    CHECK_THAT(daq.warnings()[0], Contains("comedi_soft_calibrate"));
    CHECK_THAT(daq.warnings()[0], Contains("ni_pcimio_pci-6229_comedi0"));  // the default path it tried
    CHECK(fake().count(Fn::Hardcal) == 3);  // two AI slots and the AO channel
    // Nominal AI: -10 V + 20 V * raw / 65535: raw 0 -> -10 V, raw 65535 -> +10 V.
    CHECK(daq.ai_slots().to_volts[0].eval(0.0) == Approx(-10.0));
    CHECK(daq.ai_slots().to_volts[1].eval(65535.0) == Approx(10.0));
    // Nominal AO: (v + 10) * 65535 / 20: safe 5 V -> 49151.25 -> 49151 (nearest), 0 V -> 32767.5 ->
    // 32768, 10 V -> 65535.
    CHECK(fake().ao_writes().back().a[4] == 49151);
    CHECK(daq.valve_code(0.0) == 32768u);
    CHECK(daq.valve_code(10.0) == 65535u);
}

TEST_CASE("a calibration file without the valve's channel falls back for that channel only", "[comedi]") {
    fake().reset();
    fake().softcal_has_ao = false;
    ComediDaq daq(suspd::test::fake_comedi_api());
    daq.open(suspd::test::bench_map());
    REQUIRE(daq.warnings().size() == 1);
    CHECK_THAT(daq.warnings()[0], Contains("AO channel 0"));
    CHECK_THAT(daq.warnings()[0], Contains("comedi_soft_calibrate"));
    CHECK(fake().count(Fn::Hardcal) == 1);
}

TEST_CASE("a missing device node says what to check", "[comedi][errors]") {
    fake().reset();
    fake().open_errno = ENOENT;
    require_open_fails(suspd::test::bench_map(), {"/dev/comedi0", "no such device node", "ni_pcimio"});
    CHECK(fake().count(Fn::DataWrite) == 0);
}

TEST_CASE("permission denied tells the user to join group iocard", "[comedi][errors]") {
    fake().reset();
    fake().open_errno = EACCES;
    require_open_fails(suspd::test::bench_map(), {"permission denied", "group iocard", "0660 root:iocard"});
    CHECK(fake().count(Fn::DataWrite) == 0);
}

TEST_CASE("a board mismatch names both boards", "[comedi][errors]") {
    fake().reset();
    fake().board = "pci-6221";
    require_open_fails(suspd::test::bench_map(), {"pci-6221", "pci-6229", "board"});
    CHECK(fake().count(Fn::DataWrite) == 0);
    // The expected board is configurable.
    fake().reset();
    fake().board = "pci-6221";
    ChannelMap m = suspd::test::bench_map();
    m.board = "pci-6221";
    ComediDaq daq(suspd::test::fake_comedi_api());
    daq.open(m);
    CHECK(daq.is_open());
}

TEST_CASE("a board without the second counter is refused, naming the channel", "[comedi][errors]") {
    fake().reset();
    fake().subdevices[12].type = COMEDI_SUBD_UNUSED;
    require_open_fails(suspd::test::bench_map(), {"wheel position", "counter number 2", "only 1 counter:"});
    CHECK(fake().count(Fn::DataWrite) == 0);
}

TEST_CASE("missing AI or AO subdevices are refused", "[comedi][errors]") {
    fake().reset();
    fake().subdevices[0].type = COMEDI_SUBD_UNUSED;
    require_open_fails(suspd::test::bench_map(), {"no analog-input subdevice"});
    fake().reset();
    fake().subdevices[1].type = COMEDI_SUBD_UNUSED;
    require_open_fails(suspd::test::bench_map(), {"no analog-output subdevice", "valve"});
}

TEST_CASE("a channel or range the board lacks is refused", "[comedi][errors]") {
    fake().reset();
    fake().subdevices[0].n_channels = 8;  // a board with 8 AI channels cannot pair AI 1 with AI 9
    require_open_fails(suspd::test::bench_map(), {"does not fit", "8 AI", "road position: AI channel 0 cannot be differential"});

    fake().reset();
    ChannelMap m = suspd::test::bench_map();
    m.accel.channel = 12;
    m.accel.aref = Aref::Ground;
    fake().subdevices[0].n_channels = 8;
    m.road.analog.aref = Aref::Ground;
    require_open_fails(m, {"accel: AI channel 12 does not exist (the card has AI 0..7)"});

    fake().reset();
    m = suspd::test::bench_map();
    m.accel.range = 4;  // the 6229 has ranges 0..3
    require_open_fails(m, {"accel: AI range 4 does not exist", "ranges 0..3", "range"});

    fake().reset();
    m = suspd::test::bench_map();
    m.valve.range = 1;  // one AO range
    require_open_fails(m, {"valve: AO range 1 does not exist"});

    fake().reset();
    m = suspd::test::bench_map();
    m.valve.channel = 3;
    fake().subdevices[1].n_channels = 2;
    require_open_fails(m, {"valve: AO channel 3 does not exist"});

    fake().reset();
    fake().subdevices[11].n_channels = 1;
    require_open_fails(suspd::test::bench_map(), {"counter subdevice 11", "has 1 channels, not the 3"});
    CHECK(fake().count(Fn::DataWrite) == 0);
}

TEST_CASE("a failing counter set-up call is an error and the valve is not written", "[comedi][errors]") {
    fake().reset();
    fake().fail_fn = Fn::OtherSource;
    fake().fail_errno = EINVAL;
    require_open_fails(suspd::test::bench_map(), {"counter 0", "chassis encoder", "comedi_set_other_source(A)"});
    CHECK(fake().count(Fn::Arm) == 0);
}

TEST_CASE("a failing safe-voltage write at the end of open is an error", "[comedi][errors]") {
    fake().reset();
    fake().write_errno = EIO;
    ComediDaq daq(suspd::test::fake_comedi_api());
    CHECK_THROWS_WITH(daq.open(suspd::test::bench_map()), Contains("safe voltage"));
    CHECK_FALSE(daq.is_open());
    CHECK_FALSE(fake().is_open);
}

TEST_CASE("the real comedilib: a missing node and a non-comedi file are clear errors", "[comedi][errors]") {
    // No hardware needed: comedi_open fails with ENOENT on a path that does not exist, and
    // with ENOTTY on /dev/null (opened, but the COMEDI_DEVINFO ioctl is not understood).
    ChannelMap m = suspd::test::bench_map();
    m.device = "/nonexistent/comedi0";
    ComediDaq daq(real_comedi_api());
    CHECK_THROWS_WITH(daq.open(m), Contains("cannot open /nonexistent/comedi0: no such device node"));
    m.device = "/dev/null";
    CHECK_THROWS_WITH(daq.open(m), Contains("cannot open /dev/null") && Contains("comedi device node"));
    CHECK_FALSE(daq.is_open());
}
