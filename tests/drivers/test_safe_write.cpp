// write_safe_voltage against the fake 6229: exactly open, find AO, lock AO, calibration, one
// data_write, unlock, close; the refusal while suspd holds the card; --force and EACCES.
#include <catch2/catch.hpp>

#include <cerrno>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "bench_map.hpp"
#include "fake_comedi.hpp"
#include "suspd/drivers/safe_write.hpp"

using namespace suspd::drivers;
using suspd::test::Call;
using suspd::test::fake;
using suspd::test::Fn;
using Catch::Matchers::Contains;

namespace {

SafeOutputSpec bench_spec() { return safe_output_spec(suspd::test::bench_map()); }

SafeWriteResult run(const SafeOutputSpec& s) { return write_safe_voltage(suspd::test::fake_comedi_api(), s); }

// Every call that names a subdevice names the AO subdevice (1).
bool only_ao_touched() {
    for (const Call& c : fake().log) {
        switch (c.fn) {
            case Fn::Lock:
            case Fn::Unlock:
            case Fn::NChannels:
            case Fn::Maxdata:
            case Fn::Softcal:
            case Fn::Hardcal:
            case Fn::DataWrite:
            case Fn::NRanges:
            case Fn::Reset:
            case Fn::GateSource:
            case Fn::OtherSource:
            case Fn::CounterMode:
            case Fn::Arm:
                if (c.a[0] != 1) return false;
                break;
            case Fn::InsnList: return false;
            default: break;
        }
    }
    return true;
}

}  // namespace

static_assert(noexcept(write_safe_voltage(std::declval<const ComediApi&>(), std::declval<const SafeOutputSpec&>())));

TEST_CASE("safe_output_spec takes the valve's entry of the channel map", "[safe_write]") {
    const SafeOutputSpec s = bench_spec();
    CHECK(s.device == "/dev/comedi0");
    CHECK(s.ao_subdevice == -1);
    CHECK(s.channel == 0);
    CHECK(s.range == 0);
    CHECK(s.safe_v == 5.0);
    CHECK(s.calibration_file.empty());
    CHECK_FALSE(s.force);
}

TEST_CASE("safe write: open, find AO, lock AO, calibration, one data_write, unlock, close and nothing else",
          "[safe_write]") {
    fake().reset();
    const SafeWriteResult r = run(bench_spec());
    INFO(r.message);
    REQUIRE(r.ok);
    CHECK(r.err == 0);
    CHECK(r.locked);
    CHECK(r.warnings.empty());
    const std::vector<Fn> seq{Fn::Open,           Fn::FindSubdevice, Fn::Lock,    Fn::NChannels,
                              Fn::Maxdata,        Fn::DefaultCalPath, Fn::ParseCal, Fn::Softcal,
                              Fn::CleanupCal,     Fn::DataWrite,     Fn::Unlock,  Fn::Close};
    CHECK(fake().sequence() == seq);
    CHECK(only_ao_touched());
    CHECK(fake().calls(Fn::FindSubdevice)[0].a[0] == COMEDI_SUBD_AO);
    // The soft-calibrated AO polynomial 32768 + 3276.8 v: 5 V -> 49152, on AO 0, range 0, AREF_GROUND.
    const auto w = fake().ao_writes();
    REQUIRE(w.size() == 1);
    CHECK(w[0].a[1] == 0);
    CHECK(w[0].a[2] == 0);
    CHECK(w[0].a[3] == AREF_GROUND);
    CHECK(w[0].a[4] == 49152);
    CHECK(r.code == 49152u);
    CHECK_THAT(r.message, Contains("5.000 V") && Contains("AO channel 0 of /dev/comedi0"));
    CHECK(fake().locked == decltype(fake().locked){});
    CHECK_FALSE(fake().is_open);
}

TEST_CASE("safe write: a given AO subdevice and calibration file skip the look-ups", "[safe_write]") {
    fake().reset();
    SafeOutputSpec s = bench_spec();
    s.ao_subdevice = 1;
    s.calibration_file = "/etc/suspd/card.cal";
    const SafeWriteResult r = run(s);
    REQUIRE(r.ok);
    const std::vector<Fn> seq{Fn::Open,    Fn::Lock,       Fn::NChannels, Fn::Maxdata, Fn::ParseCal, Fn::Softcal,
                              Fn::CleanupCal, Fn::DataWrite, Fn::Unlock,    Fn::Close};
    CHECK(fake().sequence() == seq);
}

TEST_CASE("safe write without a calibration file: the nominal conversion, with the calibration caution", "[safe_write]") {
    fake().reset();
    fake().have_calibration = false;
    const SafeWriteResult r = run(bench_spec());
    REQUIRE(r.ok);
    // Nominal (v + 10) * 65535 / 20: 5 V -> 49151.25 -> 49151.
    CHECK(r.code == 49151u);
    CHECK(fake().ao_writes().at(0).a[4] == 49151);
    REQUIRE(r.warnings.size() == 1);
    CHECK_THAT(r.warnings[0], Contains("nominal conversion"));
    CHECK(r.warnings[0].find("-8 V") < r.warnings[0].find("comedi_soft_calibrate -f"));
    CHECK(fake().count(Fn::Hardcal) == 1);
    CHECK(fake().count(Fn::CleanupCal) == 0);
    CHECK(only_ao_touched());
}

TEST_CASE("safe write while suspd holds the AO subdevice: refused, nothing written", "[safe_write]") {
    fake().reset();
    fake().locked_other[1] = true;
    const SafeWriteResult r = run(bench_spec());
    CHECK_FALSE(r.ok);
    CHECK(r.err == EBUSY);
    CHECK_THAT(r.message,
               Contains("suspd is running and holds the card; it keeps the valve safe itself; use --force to write anyway"));
    CHECK(fake().sequence() == std::vector<Fn>{Fn::Open, Fn::FindSubdevice, Fn::Lock, Fn::Close});
}

TEST_CASE("safe write --force while suspd holds it: tried without the lock, the kernel's EACCES reported", "[safe_write]") {
    fake().reset();
    fake().locked_other[1] = true;
    SafeOutputSpec s = bench_spec();
    s.force = true;
    const SafeWriteResult r = run(s);
    CHECK_FALSE(r.ok);
    CHECK_FALSE(r.locked);
    CHECK(r.err == EACCES);
    CHECK_THAT(r.message, Contains("refused (EACCES)") && Contains("not") && Contains("systemctl stop suspd"));
    REQUIRE_FALSE(r.warnings.empty());
    CHECK_THAT(r.warnings[0], Contains("--force") && Contains("without the lock"));
    CHECK(fake().count(Fn::DataWrite) == 1);  // one attempt
    CHECK(fake().count(Fn::Unlock) == 0);     // never locked, never unlocked
    CHECK(fake().log.back().fn == Fn::Close);
    CHECK(only_ao_touched());
}

TEST_CASE("safe write --force on a free card locks as usual", "[safe_write]") {
    fake().reset();
    SafeOutputSpec s = bench_spec();
    s.force = true;
    const SafeWriteResult r = run(s);
    REQUIRE(r.ok);
    CHECK(r.locked);
    CHECK(r.warnings.empty());
}

TEST_CASE("safe write: a lock failing for another reason warns and writes", "[safe_write]") {
    fake().reset();
    fake().lock_errno = EINVAL;
    const SafeWriteResult r = run(bench_spec());
    REQUIRE(r.ok);
    CHECK_FALSE(r.locked);
    REQUIRE(r.warnings.size() == 1);
    CHECK_THAT(r.warnings[0], Contains("cannot lock AO subdevice 1"));
    CHECK_THAT(r.message, Contains("without the lock"));
    CHECK(fake().count(Fn::Unlock) == 0);
}

TEST_CASE("safe write failures: each a clear message, never a throw, the device closed", "[safe_write]") {
    fake().reset();
    fake().open_errno = ENOENT;
    SafeWriteResult r = run(bench_spec());
    CHECK_FALSE(r.ok);
    CHECK(r.err == ENOENT);
    CHECK_THAT(r.message, Contains("no such device node") && Contains("nothing was written"));
    CHECK(fake().sequence() == std::vector<Fn>{Fn::Open});

    fake().reset();
    fake().subdevices[1].type = COMEDI_SUBD_UNUSED;
    r = run(bench_spec());
    CHECK_FALSE(r.ok);
    CHECK_THAT(r.message, Contains("no analog-output subdevice"));
    CHECK(fake().log.back().fn == Fn::Close);

    fake().reset();
    SafeOutputSpec s = bench_spec();
    s.channel = 4;
    r = run(s);
    CHECK_FALSE(r.ok);
    CHECK_THAT(r.message, Contains("AO channel 4 does not exist") && Contains("channels 0..3"));
    CHECK(fake().count(Fn::DataWrite) == 0);
    CHECK(fake().count(Fn::Unlock) == 1);
    CHECK(fake().log.back().fn == Fn::Close);

    fake().reset();
    fake().write_errno = EIO;
    r = run(bench_spec());
    CHECK_FALSE(r.ok);
    CHECK(r.err == EIO);
    CHECK_THAT(r.message, Contains("failed: Input/output error"));
    CHECK(fake().count(Fn::Unlock) == 1);
    CHECK(fake().log.back().fn == Fn::Close);

    fake().reset();
    fake().have_calibration = false;
    fake().hardcal_fails = true;
    r = run(bench_spec());
    CHECK_FALSE(r.ok);
    CHECK_THAT(r.message, Contains("no conversion polynomial"));
    CHECK(fake().count(Fn::DataWrite) == 0);

    for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
        fake().reset();
        s = bench_spec();
        s.safe_v = bad;
        r = run(s);
        CHECK_FALSE(r.ok);
        CHECK_THAT(r.message, Contains("finite"));
        CHECK(fake().log.empty());  // the card was not even opened
    }
}

TEST_CASE("safe write with the real comedilib: a missing node is a clear failure", "[safe_write]") {
    SafeOutputSpec s = bench_spec();
    s.device = "/nonexistent/comedi0";
    const SafeWriteResult r = write_safe_voltage(real_comedi_api(), s);
    CHECK_FALSE(r.ok);
    CHECK_THAT(r.message, Contains("cannot open /nonexistent/comedi0: no such device node"));
}
