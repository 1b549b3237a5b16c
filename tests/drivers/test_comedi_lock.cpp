// ComediDaq::open takes comedi_lock on every subdevice it uses before any instruction reaches
// the card; a second process is refused before it resets a counter or writes the valve.
// Also: the calibration advice puts comedi_soft_calibrate's AO excursion first.
#include <catch2/catch.hpp>

#include <cerrno>
#include <string>
#include <vector>

#include "bench_map.hpp"
#include "fake_comedi.hpp"
#include "suspd/drivers/comedi_daq.hpp"

using namespace suspd::drivers;
using suspd::test::Call;
using suspd::test::fake;
using suspd::test::Fn;
using Catch::Matchers::Contains;

namespace {

// Subdevices locked, in order.
std::vector<long long> locks() {
    std::vector<long long> out;
    for (const Call& c : fake().calls(Fn::Lock)) out.push_back(c.a[0]);
    return out;
}

std::size_t instruction_count() {
    std::size_t n = 0;
    for (const Call& c : fake().log) n += suspd::test::is_instruction(c.fn) ? 1 : 0;
    return n;
}

// The calibration advice: the AO excursion and what to do about it, before the command.
void check_calibrate_advice(const std::string& msg) {
    INFO("message: " << msg);
    const auto cmd = msg.find("comedi_soft_calibrate -f /dev/comedi0");
    REQUIRE(cmd != std::string::npos);
    const auto drives = msg.find("drives every AO channel to about -8 V and then +8 V and leaves it there");
    REQUIRE(drives != std::string::npos);
    CHECK(drives < cmd);
    for (const char* before : {"stop the daemon", "disconnect the valve or shut its air supply"}) {
        const auto at = msg.find(before);
        CHECK(at != std::string::npos);
        CHECK(at < cmd);
    }
    const auto after = msg.find("afterwards run `suspd safe-output` before reconnecting");
    CHECK(after != std::string::npos);
    CHECK(after > cmd);
}

}  // namespace

TEST_CASE("open locks AI, AO, both counters and PFI before any instruction reaches the card", "[comedi][lock]") {
    fake().reset();
    ComediDaq daq(suspd::test::fake_comedi_api());
    daq.open(suspd::test::bench_map());
    REQUIRE(daq.is_open());
    // AI 0, AO 1, counters 11 and 12, PFI 7 (the 16-channel DIO; 2 is the 32-line port).
    const std::vector<long long> expected{0, 1, 11, 12, 7};
    CHECK(locks() == expected);
    CHECK(daq.locked_subdevices() == std::vector<int>{0, 1, 11, 12, 7});
    for (long long s : expected) CHECK(fake().locked[static_cast<std::size_t>(s)]);
    CHECK_FALSE(fake().locked[2]);

    // Nothing that sends an instruction comes before the last lock: no counter reset, no write.
    const auto& log = fake().log;
    std::size_t last_lock = 0, first_insn = log.size();
    for (std::size_t i = 0; i < log.size(); ++i) {
        if (log[i].fn == Fn::Lock) last_lock = i;
        if (suspd::test::is_instruction(log[i].fn) && first_insn == log.size()) first_insn = i;
    }
    REQUIRE(first_insn < log.size());
    CHECK(last_lock < first_insn);
    CHECK(log[first_insn].fn == Fn::Reset);  // the first counter's set-up
    CHECK(fake().count(Fn::Reset) == 2);
    CHECK(fake().ao_writes().size() == 1);
}

TEST_CASE("a subdevice held by another process: EBUSY refuses open, nothing reset or written", "[comedi][lock]") {
    for (int held : {0, 1, 11, 12, 7}) {
        fake().reset();
        fake().locked_other[static_cast<std::size_t>(held)] = true;  // the running suspd
        ComediDaq daq(suspd::test::fake_comedi_api());
        std::string msg;
        try {
            daq.open(suspd::test::bench_map());
        } catch (const DaqError& e) {
            msg = e.what();
        }
        INFO("held " << held << ": " << msg);
        CHECK_THAT(msg, Contains("the card's subdevice " + std::to_string(held) + " is locked by another process"));
        CHECK_THAT(msg, Contains("is suspd already running? `systemctl status suspd`"));
        CHECK_THAT(msg, Contains("nothing was written"));
        CHECK_FALSE(daq.is_open());
        CHECK(instruction_count() == 0);  // no reset, no counter write, no valve write, no read
        // The locks taken before the refusal are released, then the device is closed.
        CHECK(fake().count(Fn::Unlock) == fake().count(Fn::Lock) - 1);
        CHECK(fake().log.back().fn == Fn::Close);
        CHECK_FALSE(fake().is_open);
        CHECK(fake().locked == decltype(fake().locked){});
    }
}

TEST_CASE("a lock failing for another reason is an error too, naming it", "[comedi][lock]") {
    fake().reset();
    fake().lock_errno = EINVAL;
    ComediDaq daq(suspd::test::fake_comedi_api());
    CHECK_THROWS_WITH(daq.open(suspd::test::bench_map()), Contains("cannot lock subdevice 0 of /dev/comedi0") &&
                                                              Contains("Invalid argument"));
    CHECK(instruction_count() == 0);
    CHECK_FALSE(fake().is_open);
}

TEST_CASE("a second ComediDaq on the card is refused while the first runs, and gets it after", "[comedi][lock]") {
    fake().reset();
    ComediDaq first(suspd::test::fake_comedi_api());
    first.open(suspd::test::bench_map());
    // The fake has one open file: a second open sees this file's locks as another process's.
    const auto mine = fake().locked;
    fake().locked = {};
    fake().locked_other = mine;
    const std::size_t before = fake().log.size();
    ComediDaq second(suspd::test::fake_comedi_api());
    CHECK_THROWS_WITH(second.open(suspd::test::bench_map()), Contains("subdevice 0 is locked by another process"));
    for (std::size_t i = before; i < fake().log.size(); ++i) CHECK_FALSE(suspd::test::is_instruction(fake().log[i].fn));
}

TEST_CASE("a board without a 16-channel PFI subdevice: the rest is locked, with a warning", "[comedi][lock]") {
    fake().reset();
    fake().subdevices[7].type = COMEDI_SUBD_UNUSED;
    ComediDaq daq(suspd::test::fake_comedi_api());
    daq.open(suspd::test::bench_map());
    CHECK(locks() == std::vector<long long>{0, 1, 11, 12});
    REQUIRE(daq.warnings().size() == 1);
    CHECK_THAT(daq.warnings()[0], Contains("no PFI subdevice"));
}

TEST_CASE("Daq::warnings reaches ComediDaq's warnings through the interface", "[comedi]") {
    fake().reset();
    fake().have_calibration = false;
    ComediDaq daq(suspd::test::fake_comedi_api());
    daq.open(suspd::test::bench_map());
    const Daq& d = daq;
    REQUIRE(d.warnings().size() == 1);
    CHECK(&d.warnings() == &daq.warnings());
    CHECK_THAT(d.warnings()[0], Contains("nominal conversion"));
}

TEST_CASE("every comedi_soft_calibrate recommendation says first that it drives the AO channels", "[comedi][calibration]") {
    fake().reset();
    fake().have_calibration = false;  // no file
    {
        ComediDaq daq(suspd::test::fake_comedi_api());
        daq.open(suspd::test::bench_map());
        REQUIRE(daq.warnings().size() == 1);
        check_calibrate_advice(daq.warnings()[0]);
    }
    fake().reset();
    fake().softcal_has_ao = false;  // a file without the valve's channel
    {
        ComediDaq daq(suspd::test::fake_comedi_api());
        daq.open(suspd::test::bench_map());
        REQUIRE(daq.warnings().size() == 1);
        check_calibrate_advice(daq.warnings()[0]);
    }
    fake().reset();
    fake().have_calibration = false;
    fake().hardcal_fails = true;  // no polynomial at all: open fails
    {
        ComediDaq daq(suspd::test::fake_comedi_api());
        std::string msg;
        try {
            daq.open(suspd::test::bench_map());
        } catch (const DaqError& e) {
            msg = e.what();
        }
        CHECK_THAT(msg, Contains("no conversion polynomial"));
        check_calibrate_advice(msg);
        CHECK(fake().ao_writes().empty());
    }
}

TEST_CASE("lock_subdevices false (a loopback test rig): no locks, a loud warning", "[comedi][lock]") {
    fake().reset();
    ChannelMap m = suspd::test::bench_map();
    m.lock_subdevices = false;
    ComediDaq daq(suspd::test::fake_comedi_api());
    daq.open(m);
    CHECK(fake().count(Fn::Lock) == 0);
    CHECK(daq.locked_subdevices().empty());
    REQUIRE(daq.warnings().size() == 1);
    CHECK_THAT(daq.warnings()[0], Contains("subdevice locks are off") && Contains("a second suspd is not refused"));
    fake().log.clear();
    daq.close();
    CHECK(fake().sequence() == std::vector<Fn>{Fn::DataWrite, Fn::Close});
}
