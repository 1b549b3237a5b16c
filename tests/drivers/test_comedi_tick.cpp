// ComediDaq's real-time side against the fake 6229: one instruction list per read, one
// write per write(), statuses instead of crashes, no allocation.
#include <catch2/catch.hpp>

#include <cerrno>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "bench_map.hpp"
#include "fake_comedi.hpp"
#include "no_alloc.hpp"
#include "suspd/drivers/comedi_daq.hpp"

using namespace suspd::drivers;
using suspd::test::fake;
using suspd::test::Fn;

namespace {
struct Opened {
    ComediDaq daq{suspd::test::fake_comedi_api()};
    explicit Opened(const ChannelMap& m = suspd::test::bench_map()) {
        daq.open(m);
        fake().log.clear();  // keep only what the ticks do
    }
};
}  // namespace

TEST_CASE("read: one insn list holding every AI channel and both counters", "[comedi][tick]") {
    fake().reset();
    Opened o;
    // Bench map: road (AI 0) and accel (AI 1) analog, chassis and wheel on counters: 2 + 2 = 4.
    REQUIRE(o.daq.insn_count() == 4);
    fake().ai_code[0] = 30000;
    fake().ai_code[1] = 40000;
    fake().counter[0] = 0xFFFFFFFEu;  // subdevice 11
    fake().counter[1] = 123456u;      // subdevice 12
    RawInputs raw;
    REQUIRE(o.daq.read(raw) == Status::Ok);
    CHECK(fake().count(Fn::InsnList) == 1);
    CHECK(fake().log.size() == 1);  // nothing else touched the card
    REQUIRE(fake().last_list_n == 4);
    const auto& l = fake().last_list;
    // Slot order road, accel; differential ranges 0: CR_PACK(chan, 0, AREF_DIFF).
    CHECK(l[0].insn == INSN_READ);
    CHECK(l[0].subdev == 0u);
    CHECK(l[0].chanspec == CR_PACK(0u, 0u, AREF_DIFF));
    CHECK(l[1].chanspec == CR_PACK(1u, 0u, AREF_DIFF));
    CHECK(l[2].subdev == 11u);
    CHECK(l[3].subdev == 12u);
    CHECK(l[2].chanspec == CR_PACK(0u, 0u, 0u));
    for (unsigned i = 0; i < 4; ++i) CHECK(l[i].n == 1u);
    CHECK(raw.ai[0] == 30000u);  // road
    CHECK(raw.ai[1] == 40000u);  // accel
    CHECK(raw.counter[0] == 0xFFFFFFFEu);
    CHECK(raw.counter[1] == 123456u);
    CHECK(raw.t_ns > 0);
}

TEST_CASE("read: the list shrinks with the map (one counter, three AI)", "[comedi][tick]") {
    fake().reset();
    ChannelMap m = suspd::test::bench_map();
    m.wheel.kind = PositionChannel::Kind::Analog;
    m.wheel.analog = AnalogInput{2, 1, Aref::Ground, 0.02, 0.0};
    Opened o(m);
    // AI: wheel, road, accel (3) + counter 0 only (1) = 4; counter 1 reads back as 0.
    REQUIRE(o.daq.insn_count() == 4);
    fake().counter[1] = 77;
    RawInputs raw;
    REQUIRE(o.daq.read(raw) == Status::Ok);
    CHECK(fake().last_list[0].chanspec == CR_PACK(2u, 1u, AREF_GROUND));
    CHECK(fake().last_list[3].subdev == 11u);
    CHECK(raw.counter[1] == 0u);
}

TEST_CASE("write: one data_write per write, safe writes the safe code", "[comedi][tick]") {
    fake().reset();
    Opened o;
    REQUIRE(o.daq.write(5.0) == Status::Ok);
    REQUIRE(o.daq.write(2.5) == Status::Ok);
    // AO polynomial 32768 + 3276.8 v: 5 V -> 49152, 2.5 V -> 40960.
    REQUIRE(fake().log.size() == 2);
    CHECK(fake().log[0].a[4] == 49152);
    CHECK(fake().log[1].a[4] == 40960);
    CHECK(o.daq.last_written() == 2.5);
    REQUIRE(o.daq.safe() == Status::Ok);  // safe 5 V -> 49152
    CHECK(fake().log.back().a[4] == 49152);
    CHECK(o.daq.last_written() == 5.0);
    // A non-finite command drives the valve to safe, never to a garbage code.
    REQUIRE(o.daq.write(2.5) == Status::Ok);
    REQUIRE(o.daq.write(std::numeric_limits<double>::quiet_NaN()) == Status::Ok);
    CHECK(fake().log.back().a[4] == 49152);
    CHECK(o.daq.last_written() == 5.0);
    CHECK(fake().count(Fn::DataWrite) == 5);
}

TEST_CASE("write: the valve's slew limit caps the step per write", "[comedi][tick]") {
    fake().reset();
    ChannelMap m = suspd::test::bench_map();
    m.valve.slew_v_per_s = 100.0;  // at 1 kHz: 100 / 1000 = 0.1 V per write
    Opened o(m);
    REQUIRE(o.daq.write(0.0) == Status::Ok);  // from the safe 5 V
    CHECK(o.daq.last_written() == Approx(4.9));
    REQUIRE(o.daq.write(0.0) == Status::Ok);
    CHECK(o.daq.last_written() == Approx(4.8));
    // safe() is not slew-limited: the safe state must be reached at once.
    REQUIRE(o.daq.safe() == Status::Ok);
    CHECK(o.daq.last_written() == 5.0);
    REQUIRE(o.daq.write(10.0) == Status::Ok);
    CHECK(o.daq.last_written() == Approx(5.1));
}

TEST_CASE("ETIME is Timeout, another errno ReadError, a short count ReadError (EIO), a failed write WriteError",
          "[comedi][tick]") {
    fake().reset();
    Opened o;
    RawInputs raw;
    raw.ai[0] = 999;
    // An AI conversion timeout: comedi_do_insnlist returns -1 with errno ETIME.
    fake().insn_errno = ETIME;
    CHECK(o.daq.read(raw) == Status::Timeout);
    CHECK(o.daq.last_errno() == ETIME);
    CHECK(raw.ai[0] == 999u);  // nothing half-read is handed over
    fake().insn_errno = EIO;
    CHECK(o.daq.read(raw) == Status::ReadError);
    CHECK(o.daq.last_errno() == EIO);
    fake().insn_errno = EINVAL;
    const Daq& d = o.daq;  // through the interface
    CHECK(o.daq.read(raw) == Status::ReadError);
    CHECK(d.last_errno() == EINVAL);
    // A partial count (the kernel never returns one) is still not Ok.
    fake().insn_errno = 0;
    fake().insn_short = 2;
    CHECK(o.daq.read(raw) == Status::ReadError);
    CHECK(o.daq.last_errno() == EIO);
    CHECK(raw.ai[0] == 999u);
    fake().insn_short = -1;
    CHECK(o.daq.read(raw) == Status::Ok);

    REQUIRE(o.daq.write(4.0) == Status::Ok);
    fake().write_errno = EIO;
    CHECK(o.daq.write(6.0) == Status::WriteError);
    CHECK(o.daq.last_written() == 4.0);  // the valve still holds what was last written
    CHECK(o.daq.safe() == Status::WriteError);
    CHECK(fake().count(Fn::InsnList) == 5);
}

TEST_CASE("Status keeps its recorded numbers, Timeout replaces ShortRead", "[comedi][tick]") {
    CHECK(static_cast<int>(Status::Ok) == 0);
    CHECK(static_cast<int>(Status::ReadError) == 1);
    CHECK(static_cast<int>(Status::Timeout) == 2);
    CHECK(static_cast<int>(Status::WriteError) == 3);
    CHECK(static_cast<int>(Status::NotOpen) == 4);
    CHECK(std::string(to_string(Status::Timeout)) == "timeout");
    CHECK(std::string(to_string(Status::ReadError)) == "read_error");
}

TEST_CASE("write: valve_clamped says the command was beyond the valve's range", "[comedi][tick]") {
    fake().reset();
    Opened o;
    const Daq& d = o.daq;
    REQUIRE(o.daq.write(12.0) == Status::Ok);
    CHECK(d.valve_clamped());
    CHECK(o.daq.last_written() == 10.0);
    REQUIRE(o.daq.write(10.0) == Status::Ok);  // at the limit, not beyond
    CHECK_FALSE(d.valve_clamped());
    REQUIRE(o.daq.write(-0.5) == Status::Ok);
    CHECK(d.valve_clamped());
    REQUIRE(o.daq.safe() == Status::Ok);
    CHECK_FALSE(d.valve_clamped());
    REQUIRE(o.daq.write(std::numeric_limits<double>::quiet_NaN()) == Status::Ok);
    CHECK_FALSE(d.valve_clamped());  // non-finite goes to safe; it is not saturation
}

TEST_CASE("before open and after close: NotOpen, and close writes safe then closes", "[comedi][tick]") {
    fake().reset();
    ComediDaq daq(suspd::test::fake_comedi_api());
    RawInputs raw;
    CHECK(daq.read(raw) == Status::NotOpen);
    CHECK(daq.write(1.0) == Status::NotOpen);
    CHECK(daq.safe() == Status::NotOpen);
    CHECK(fake().log.empty());

    daq.open(suspd::test::bench_map());
    REQUIRE(daq.write(5.0) == Status::Ok);
    fake().log.clear();
    daq.close();
    // The safe write, the five unlocks (PFI, counters, AO, AI: the reverse of locking), close.
    const std::vector<Fn> seq{Fn::DataWrite, Fn::Unlock, Fn::Unlock, Fn::Unlock, Fn::Unlock, Fn::Unlock, Fn::Close};
    REQUIRE(fake().sequence() == seq);
    CHECK(fake().log[0].a[0] == 1);  // AO subdevice
    CHECK(fake().log[0].a[4] == 49152);
    CHECK(fake().log[1].a[0] == 7);
    CHECK(fake().log[5].a[0] == 0);
    CHECK(fake().locked == decltype(fake().locked){});
    CHECK(daq.read(raw) == Status::NotOpen);
}

TEST_CASE("read, write and safe do not allocate", "[comedi][tick][rt]") {
    fake().reset();
    Opened o;
    RawInputs raw;
    int ok = 0;
    suspd::test::NoAllocScope guard;
    for (int k = 0; k < 2000; ++k) {
        ok += o.daq.read(raw) == Status::Ok;
        ok += o.daq.write(5.0 + 0.001 * (k % 100)) == Status::Ok;
        if (k % 500 == 0) ok += o.daq.safe() == Status::Ok;
    }
    REQUIRE(guard.allocations() == 0);
    CHECK(ok == 4004);
    CHECK(fake().dropped == 0u);
}
