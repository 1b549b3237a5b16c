// ComediDaq with the road servo on the card's second AO channel, against the fake 6229: its
// set-up at open (range, calibration, the rest code once), both AO writes of a tick in one
// instruction list, the stroke clamp, a held command for a non-finite one, errors, close.
#include <catch2/catch.hpp>

#include <cerrno>
#include <cmath>
#include <limits>
#include <string>

#include "bench_map.hpp"
#include "fake_comedi.hpp"
#include "no_alloc.hpp"
#include "suspd/drivers/comedi_daq.hpp"

using namespace suspd::drivers;
using suspd::test::fake;
using suspd::test::Fn;
using Catch::Matchers::Contains;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The bench map with the servo on AO 1: 100 V/m, 0 V at rest, 0.04 m of stroke (+-4 V).
ChannelMap servo_map() {
    ChannelMap m = suspd::test::bench_map();
    m.road_servo.enabled = true;
    m.road_servo.channel = 1;
    m.road_servo.range = 0;
    m.road_servo.volts_per_m = 100.0;
    m.road_servo.offset_v = 0.0;
    m.road_servo.stroke_m = 0.04;
    return m;
}

struct Opened {
    ComediDaq daq{suspd::test::fake_comedi_api()};
    explicit Opened(const ChannelMap& m = servo_map()) {
        daq.open(m);
        fake().log.clear();  // keep only what the ticks do
    }
};

// The fake's AO polynomial: code = 32768 + 3276.8 V, rounded to nearest.
//   valve 5 V -> 49152, 2.5 V -> 40960
//   road  0 m (0 V) -> 32768; 0.01 m (1 V) -> 36044.8 -> 36045; 0.02 m (2 V) -> 39321.6 -> 39322;
//         0.04 m (4 V) -> 45875.2 -> 45875; -0.04 m (-4 V) -> 19660.8 -> 19661
constexpr lsampl_t kRest = 32768, kRoad10mm = 36045, kRoad20mm = 39322, kStrokeUp = 45875, kStrokeDown = 19661;

std::string open_error(const ChannelMap& m) {
    ComediDaq daq(suspd::test::fake_comedi_api());
    try {
        daq.open(m);
    } catch (const DaqError& e) {
        return e.what();
    }
    return {};
}

}  // namespace

TEST_CASE("servo open: its range and calibration are looked up, then the rest code follows the safe voltage",
          "[comedi][servo]") {
    fake().reset();
    ComediDaq daq(suspd::test::fake_comedi_api());
    daq.open(servo_map());
    CHECK(daq.has_road_servo());
    CHECK(daq.last_road() == 0.0);
    CHECK(daq.warnings().empty());
    // The AO polynomial of the servo's channel (subdevice 1, channel 1, range 0, from physical).
    bool softcal_servo = false;
    for (const auto& c : fake().calls(Fn::Softcal))
        softcal_servo = softcal_servo || (c.a[0] == 1 && c.a[1] == 1 && c.a[2] == 0 && c.a[3] == 1);
    CHECK(softcal_servo);
    bool ranges_servo = false;
    for (const auto& c : fake().calls(Fn::NRanges)) ranges_servo = ranges_servo || (c.a[0] == 1 && c.a[1] == 1);
    CHECK(ranges_servo);
    // Two AO writes, the safe voltage first, the road's rest code last: nothing else after them.
    const auto ao = fake().ao_writes();
    REQUIRE(ao.size() == 2);
    CHECK(ao[0].a[1] == 0);  // valve
    CHECK(ao[0].a[4] == 49152);
    CHECK(ao[1].a[1] == 1);  // road servo
    CHECK(ao[1].a[2] == 0);  // range
    CHECK(ao[1].a[3] == AREF_GROUND);
    CHECK(ao[1].a[4] == kRest);
    CHECK(fake().log.back().fn == Fn::DataWrite);
    CHECK(fake().log.back().a[1] == 1);
    CHECK(daq.road_code(0.0) == kRest);

    // A rest position off 0 V: offset 1.5 V -> 32768 + 4915.2 = 37683.2 -> 37683.
    fake().reset();
    ChannelMap m = servo_map();
    m.road_servo.offset_v = 1.5;
    ComediDaq off(suspd::test::fake_comedi_api());
    off.open(m);
    CHECK(fake().ao_value[1] == 37683u);
    CHECK(fake().ao_write_count[1] == 1u);
}

TEST_CASE("servo write_outputs: one instruction list of two INSN_WRITEs, valve then road", "[comedi][servo][tick]") {
    fake().reset();
    Opened o;
    REQUIRE(o.daq.write_outputs(2.5, 0.01) == Status::Ok);
    REQUIRE(fake().log.size() == 1);  // one ioctl, nothing else
    CHECK(fake().log[0].fn == Fn::InsnList);
    REQUIRE(fake().last_list_n == 2);
    const auto& l = fake().last_list;
    for (unsigned i = 0; i < 2; ++i) {
        CHECK(l[i].insn == INSN_WRITE);
        CHECK(l[i].n == 1u);
        CHECK(l[i].subdev == 1u);
    }
    CHECK(l[0].chanspec == CR_PACK(0u, 0u, AREF_GROUND));
    CHECK(l[1].chanspec == CR_PACK(1u, 0u, AREF_GROUND));
    CHECK(fake().last_list_data[0] == 40960u);
    CHECK(fake().last_list_data[1] == kRoad10mm);
    CHECK(fake().ao_value[0] == 40960u);
    CHECK(fake().ao_value[1] == kRoad10mm);
    CHECK(o.daq.last_written() == 2.5);
    CHECK(o.daq.last_road() == 0.01);

    // A whole tick, read and write, through the interface: two ioctls.
    fake().log.clear();
    Daq& d = o.daq;
    RawInputs raw;
    REQUIRE(d.read(raw) == Status::Ok);
    REQUIRE(d.write_outputs(5.0, 0.02) == Status::Ok);
    CHECK(fake().log.size() == 2);
    CHECK(fake().count(Fn::InsnList) == 2);
    CHECK(fake().count(Fn::DataWrite) == 0);
    CHECK(fake().ao_value[1] == kRoad20mm);
    CHECK(d.last_road() == 0.02);
    CHECK(d.has_road_servo());

    // The valve stage is the same as write()'s: its range clamp, and non-finite -> safe while
    // the road goes on as commanded.
    REQUIRE(d.write_outputs(12.0, 0.01) == Status::Ok);
    CHECK(fake().last_list_data[0] == 65535u);
    CHECK(d.valve_clamped());
    REQUIRE(d.write_outputs(kNaN, 0.02) == Status::Ok);
    CHECK(fake().last_list_data[0] == 49152u);  // safe 5 V
    CHECK(fake().last_list_data[1] == kRoad20mm);
}

TEST_CASE("servo write_outputs: the command is clamped to the stroke, a non-finite one holds the last",
          "[comedi][servo][tick]") {
    fake().reset();
    Opened o;
    REQUIRE(o.daq.write_outputs(5.0, 0.1) == Status::Ok);  // 0.1 m: beyond the 0.04 m stroke
    CHECK(fake().last_list_data[1] == kStrokeUp);
    CHECK(o.daq.last_road() == 0.04);
    CHECK(o.daq.road_stage().clamped());
    REQUIRE(o.daq.write_outputs(5.0, -1.0) == Status::Ok);
    CHECK(fake().last_list_data[1] == kStrokeDown);
    CHECK(o.daq.last_road() == -0.04);
    REQUIRE(o.daq.write_outputs(5.0, 0.04) == Status::Ok);  // at the stroke, not beyond
    CHECK_FALSE(o.daq.road_stage().clamped());

    REQUIRE(o.daq.write_outputs(5.0, 0.02) == Status::Ok);
    for (double bad : {kNaN, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
        REQUIRE(o.daq.write_outputs(5.0, bad) == Status::Ok);
        CHECK(fake().last_list_data[1] == kRoad20mm);  // the drive keeps the last position
        CHECK(o.daq.last_road() == 0.02);
        CHECK_FALSE(o.daq.road_stage().clamped());
    }
}

TEST_CASE("servo write_outputs: a failed list is WriteError, with errno, EIO for a short count", "[comedi][servo][tick]") {
    fake().reset();
    Opened o;
    REQUIRE(o.daq.write_outputs(4.0, 0.01) == Status::Ok);
    fake().insn_errno = EINVAL;
    CHECK(o.daq.write_outputs(6.0, 0.02) == Status::WriteError);
    CHECK(o.daq.last_errno() == EINVAL);
    CHECK(o.daq.last_written() == 4.0);  // what was last written, still
    CHECK(o.daq.last_road() == 0.01);
    fake().insn_errno = 0;
    fake().insn_short = 1;  // the valve written, the road not
    CHECK(o.daq.write_outputs(6.0, 0.02) == Status::WriteError);
    CHECK(o.daq.last_errno() == EIO);
    CHECK(o.daq.last_road() == 0.01);
    fake().insn_short = -1;
    fake().write_errno = EIO;  // the AO refuses
    CHECK(o.daq.write_outputs(6.0, 0.02) == Status::WriteError);
    CHECK(o.daq.last_errno() == EIO);
    fake().write_errno = 0;
    CHECK(o.daq.write_outputs(6.0, 0.02) == Status::Ok);
    CHECK(o.daq.last_road() == 0.02);

    // Closed: NotOpen, nothing sent.
    o.daq.close();
    fake().log.clear();
    CHECK(o.daq.write_outputs(5.0, 0.0) == Status::NotOpen);
    CHECK(fake().log.empty());
}

TEST_CASE("servo: safe() and close() leave the road where the loop put it", "[comedi][servo]") {
    fake().reset();
    Opened o;
    REQUIRE(o.daq.write_outputs(2.5, 0.02) == Status::Ok);
    const unsigned road_writes = fake().ao_write_count[1];
    REQUIRE(o.daq.safe() == Status::Ok);
    CHECK(fake().ao_value[0] == 49152u);
    o.daq.close();
    // The valve went to safe; the road's DAC was not touched (no step home: the loop ramps it).
    CHECK(fake().ao_write_count[1] == road_writes);
    CHECK(fake().ao_value[1] == kRoad20mm);
    CHECK(fake().ao_value[0] == 49152u);
    CHECK(o.daq.last_road() == 0.02);
}

TEST_CASE("without a road servo, write_outputs is write: one comedi_data_write of the valve", "[comedi][servo][tick]") {
    fake().reset();
    Opened o(suspd::test::bench_map());
    CHECK_FALSE(o.daq.has_road_servo());
    REQUIRE(o.daq.write_outputs(2.5, 0.03) == Status::Ok);
    REQUIRE(fake().log.size() == 1);
    CHECK(fake().log[0].fn == Fn::DataWrite);
    CHECK(fake().log[0].a[1] == 0);
    CHECK(fake().log[0].a[4] == 40960);
    CHECK(fake().count(Fn::InsnList) == 0);
    CHECK(fake().ao_write_count[1] == 0u);  // AO 1 never written, at open or since
    CHECK(o.daq.last_written() == 2.5);
    CHECK(o.daq.last_road() == 0.0);
}

TEST_CASE("servo open: a channel or range the card lacks is refused, and nothing is written", "[comedi][servo][errors]") {
    fake().reset();
    ChannelMap m = servo_map();
    m.road_servo.channel = 4;  // the 6229 has AO 0..3
    std::string msg = open_error(m);
    CHECK_THAT(msg, Contains("does not fit"));
    CHECK_THAT(msg, Contains("road_servo: AO channel 4 does not exist (the card has AO 0..3)"));
    CHECK(fake().count(Fn::DataWrite) == 0);

    fake().reset();
    fake().subdevices[1].n_channels = 1;  // a card with one AO channel: no room for the servo
    msg = open_error(servo_map());
    CHECK_THAT(msg, Contains("road_servo: AO channel 1 does not exist (the card has AO 0..0)"));
    CHECK(fake().count(Fn::DataWrite) == 0);

    fake().reset();
    m = servo_map();
    m.road_servo.range = 1;  // the 6229's AO has one range
    msg = open_error(m);
    CHECK_THAT(msg, Contains("road_servo: AO range 1 does not exist on AO channel 1"));
    CHECK_THAT(msg, Contains("ranges 0..0"));
    CHECK(fake().count(Fn::DataWrite) == 0);
    CHECK_FALSE(fake().is_open);

    fake().reset();
    m = servo_map();
    m.road_servo.channel = 0;  // the valve's
    CHECK_THAT(open_error(m), Contains("road_servo: AO channel 0 is the valve's"));
    CHECK(fake().count(Fn::DataWrite) == 0);
}

TEST_CASE("servo calibration: the same fall-backs and warnings as the valve's", "[comedi][servo][calibration]") {
    fake().reset();
    fake().softcal_has_ao = false;
    ComediDaq daq(suspd::test::fake_comedi_api());
    daq.open(servo_map());
    REQUIRE(daq.warnings().size() == 2);  // the valve's channel and the servo's
    CHECK_THAT(daq.warnings()[1], Contains("AO channel 1 range 0 (road servo)"));
    CHECK_THAT(daq.warnings()[1], Contains("comedi_soft_calibrate"));
    CHECK(fake().count(Fn::Hardcal) == 2);

    // No file: the nominal inverse (v + 10) * 65535 / 20: 0 V -> 32767.5 -> 32768 (to even),
    // 1 V -> 36044.25 -> 36044.
    fake().reset();
    fake().have_calibration = false;
    ComediDaq nominal(suspd::test::fake_comedi_api());
    nominal.open(servo_map());
    CHECK(fake().count(Fn::Hardcal) == 4);  // two AI slots, the valve, the servo
    CHECK(fake().ao_value[1] == 32768u);
    CHECK(nominal.road_code(0.01) == 36044u);

}

TEST_CASE("servo write_outputs does not allocate", "[comedi][servo][rt]") {
    fake().reset();
    Opened o;
    RawInputs raw;
    int ok = 0;
    suspd::test::NoAllocScope guard;
    for (int k = 0; k < 2000; ++k) {
        ok += o.daq.read(raw) == Status::Ok;
        ok += o.daq.write_outputs(5.0 + 0.001 * (k % 100), 0.01 * std::sin(0.01 * k)) == Status::Ok;
    }
    REQUIRE(guard.allocations() == 0);
    CHECK(ok == 4000);
    CHECK(fake().dropped == 0u);
}
