// Every SimDaq fault kind, shown against a fault-free reference run with the same commands.
// Tick k of a run samples t = k ms; windows start and end half-way between ticks, so
// [k0 + 0.5 ms, k1 + 0.5 ms) covers exactly ticks k0+1 .. k1.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

#include "sim_run.hpp"

using namespace suspd::drivers;
using suspd::test::Tick;
using Catch::Matchers::Contains;

namespace {

constexpr int kTicks = 1500;

std::vector<Tick> with_faults(std::vector<Fault> faults, const ChannelMap& m = suspd::test::bench_map()) {
    SimDaqConfig c = suspd::test::bench_config();
    c.faults = std::move(faults);
    return suspd::test::run(c, m, kTicks);
}

const std::vector<Tick>& reference() {
    static const std::vector<Tick> r = suspd::test::run(suspd::test::bench_config(), suspd::test::bench_map(), kTicks);
    return r;
}

bool in(int k, int first, int last) { return k >= first && k <= last; }

}  // namespace

TEST_CASE("fault names parse both ways", "[sim_faults]") {
    for (const char* name : {"stuck", "nan_code", "out_of_range", "read_error", "counter_jump", "counter_wrap",
                             "noise_burst", "valve_stuck", "late_tick"}) {
        Fault::Kind k{};
        REQUIRE(parse_fault_kind(name, k));
        CHECK(std::string(to_string(k)) == name);
    }
    Fault::Kind k{};
    CHECK_FALSE(parse_fault_kind("stuck_at", k));
    CHECK_FALSE(parse_fault_kind(nullptr, k));
    Signal s{};
    REQUIRE(parse_signal("wheel", s));
    CHECK(s == Signal::Wheel);
    REQUIRE(parse_signal("accel", s));
    CHECK(s == Signal::Accel);
    CHECK_FALSE(parse_signal("valve", s));
    CHECK_FALSE(fault_uses_signal(Fault::Kind::LateTick));
    CHECK(fault_uses_signal(Fault::Kind::NoiseBurst));
}

TEST_CASE("check_faults refuses faults that cannot apply", "[sim_faults]") {
    const ChannelMap m = suspd::test::bench_map();
    using K = Fault::Kind;
    CHECK(check_faults({Fault{K::NanCode, Signal::Accel, 0.1, 0.1, 0}}, m).empty());
    CHECK_THAT(check_faults({Fault{K::NanCode, Signal::Chassis, 0.1, 0.1, 0}}, m),
               Contains("fault 0 (nan_code): needs an analog signal, but chassis is read by a counter"));
    CHECK_THAT(check_faults({Fault{K::Stuck, Signal::Road, 0, 1, 0}, Fault{K::CounterWrap, Signal::Road, 0, 1, 31}}, m),
               Contains("fault 1 (counter_wrap): needs a counter signal, but road is analog"));
    CHECK_THAT(check_faults({Fault{K::CounterWrap, Signal::Wheel, 0, 1, 30}}, m), Contains("31 (2^31) or 32"));
    CHECK_THAT(check_faults({Fault{K::Stuck, Signal::Road, -1, 1, 0}}, m), Contains("start"));
    CHECK_THAT(check_faults({Fault{K::ReadError, Signal::Road, 0, -1, 0}}, m), Contains("duration"));
    CHECK_THAT(check_faults({Fault{K::NoiseBurst, Signal::Road, 0, 1, -1}}, m), Contains("RMS"));
    CHECK_THAT(check_faults({Fault{K::LateTick, Signal::Road, 0, 1, 11}}, m), Contains("0..10"));
    CHECK_THAT(check_faults({Fault{K::NanCode, Signal::Accel, 0, 1, 0}}, m, 0xFFFFFFFFu), Contains("32-bit"));
}

TEST_CASE("Stuck repeats the last raw value (counter and analog)", "[sim_faults]") {
    // Ticks 201..300 stuck on the chassis counter; ticks 401..450 on the accelerometer code.
    const auto f = with_faults({Fault{Fault::Kind::Stuck, Signal::Chassis, 0.2005, 0.1, 0},
                                Fault{Fault::Kind::Stuck, Signal::Accel, 0.4005, 0.05, 0}});
    const auto& r = reference();
    int chassis_moved = 0, accel_moved = 0;
    for (int k = 0; k < kTicks; ++k) {
        const auto u = static_cast<std::size_t>(k);
        if (in(k, 201, 300)) {
            REQUIRE(f[u].raw.counter[0] == r[200].raw.counter[0]);
            chassis_moved += r[u].raw.counter[0] != r[200].raw.counter[0];
        } else {
            REQUIRE(f[u].raw.counter[0] == r[u].raw.counter[0]);
        }
        if (in(k, 401, 450)) {
            REQUIRE(f[u].raw.ai[1] == r[400].raw.ai[1]);
            accel_moved += r[u].raw.ai[1] != r[400].raw.ai[1];
        } else {
            REQUIRE(f[u].raw.ai[1] == r[u].raw.ai[1]);
        }
        REQUIRE(f[u].raw.counter[1] == r[u].raw.counter[1]);  // other signals untouched
    }
    CHECK(chassis_moved > 90);  // the truth kept moving under the stuck reading
    CHECK(accel_moved > 40);
}

TEST_CASE("NanCode reads a code above maxdata, which Units turns into NaN", "[sim_faults]") {
    const auto f = with_faults({Fault{Fault::Kind::NanCode, Signal::Accel, 0.3005, 0.02, 0}});
    const auto& r = reference();
    for (int k = 0; k < kTicks; ++k) {
        const auto u = static_cast<std::size_t>(k);
        if (in(k, 301, 320)) {
            REQUIRE(f[u].raw.ai[1] == 65536u);  // maxdata + 1
            REQUIRE(std::isnan(f[u].eng.acc));
        } else {
            REQUIRE(f[u].raw.ai[1] == r[u].raw.ai[1]);
            REQUIRE(std::isfinite(f[u].eng.acc));
        }
    }
}

TEST_CASE("OutOfRange: the rail code for an analog signal, a 2^30 jump for a counter", "[sim_faults]") {
    const auto f = with_faults({Fault{Fault::Kind::OutOfRange, Signal::Road, 0.1005, 0.01, 0},
                                Fault{Fault::Kind::OutOfRange, Signal::Wheel, 0.2005, 0.01, 0}});
    const auto& r = reference();
    for (int k = 0; k < kTicks; ++k) {
        const auto u = static_cast<std::size_t>(k);
        REQUIRE(f[u].raw.ai[0] == (in(k, 101, 110) ? 65535u : r[u].raw.ai[0]));
        const std::uint32_t d = f[u].raw.counter[1] - r[u].raw.counter[1];
        REQUIRE(d == (in(k, 201, 210) ? (1u << 30) : 0u));
    }
    // Units sees the jump (2^30 counts = 10737.4 m) and, the window over, the way back.
    CHECK(f[205].eng.x_wheel - r[205].eng.x_wheel == Approx(1073741824.0 * 1e-5));
    CHECK(f[300].eng.x_wheel == r[300].eng.x_wheel);
}

TEST_CASE("ReadError makes read() fail while the plant keeps time", "[sim_faults]") {
    const auto f = with_faults({Fault{Fault::Kind::ReadError, Signal::Chassis, 0.1005, 0.05, 0}});
    int errors = 0;
    for (int k = 0; k < kTicks; ++k) {
        const auto u = static_cast<std::size_t>(k);
        REQUIRE(f[u].status == (in(k, 101, 150) ? Status::ReadError : Status::Ok));
        errors += f[u].status == Status::ReadError;
    }
    CHECK(errors == 50);
    CHECK(f[150].t == Approx(0.150).margin(1e-12));
    CHECK(f[151].raw.counter[0] == reference()[151].raw.counter[0]);
}

TEST_CASE("CounterJump adds its counts once, at start, and they stay", "[sim_faults]") {
    const auto f = with_faults({Fault{Fault::Kind::CounterJump, Signal::Wheel, 0.2005, 0.0, 1000.0}});
    const auto& r = reference();
    for (int k = 0; k < kTicks; ++k) {
        const auto u = static_cast<std::size_t>(k);
        REQUIRE(f[u].raw.counter[1] - r[u].raw.counter[1] == (k >= 201 ? 1000u : 0u));
    }
    // 1000 counts * 1e-5 m = 0.01 m of apparent wheel motion.
    CHECK(f[1000].eng.x_wheel - r[1000].eng.x_wheel == Approx(0.01));
}

TEST_CASE("CounterWrap puts the register on a wrap boundary and Units sees no jump", "[sim_faults]") {
    const auto& r = reference();  // initial registers 0
    SECTION("2^31: the register read as int32 flips sign") {
        const auto f = with_faults({Fault{Fault::Kind::CounterWrap, Signal::Chassis, 0.0, 1.5, 31}});
        CHECK(f[0].raw.counter[0] == 0x80000000u);  // at rest: exactly the boundary
        int flips = 0;
        for (int k = 0; k < kTicks; ++k) {
            const auto u = static_cast<std::size_t>(k);
            if (k > 0) {
                const auto a = static_cast<std::int32_t>(f[u - 1].raw.counter[0]);
                const auto b = static_cast<std::int32_t>(f[u].raw.counter[0]);
                flips += (a < 0) != (b < 0) && std::abs(static_cast<double>(a) - b) > 4.0e9;
            }
            REQUIRE(f[u].eng.x_chassis == r[u].eng.x_chassis);  // bit for bit: same motion
        }
        CHECK(flips > 0);
    }
    SECTION("2^32: the register wraps between 0xFFFFFFFF and 0") {
        SimDaqConfig c = suspd::test::bench_config();
        c.initial_count[1] = 12345;  // overridden by the fault
        c.faults = {Fault{Fault::Kind::CounterWrap, Signal::Wheel, 0.0, 1.5, 32}};
        const auto f = suspd::test::run(c, suspd::test::bench_map(), kTicks);
        CHECK(f[0].raw.counter[1] == 0u);
        int wraps = 0;
        for (int k = 1; k < kTicks; ++k) {
            const auto u = static_cast<std::size_t>(k);
            const std::uint32_t a = f[u - 1].raw.counter[1], b = f[u].raw.counter[1];
            wraps += (a > 0xF0000000u && b < 0x10000000u) || (b > 0xF0000000u && a < 0x10000000u);
            REQUIRE(f[u].eng.x_wheel == r[u].eng.x_wheel);
        }
        CHECK(wraps > 0);
    }
}

TEST_CASE("NoiseBurst adds Gaussian noise of the given RMS inside its window only", "[sim_faults]") {
    // 1000 ticks (201..1200) of N(0, (1 mm)^2) on the analog road, and of N(0, (0.1 mm)^2) =
    // 10 counts RMS on the chassis encoder. The sample RMS of n = 1000 draws has a relative
    // standard deviation 1/sqrt(2n) = 2.2 %: +-10 % is 4.5 sigma. The road's 3 um LSB and the
    // encoder's floor() add (LSB^2/12 ~ 1e-12 m^2, (0.29 count)^2) far below that.
    const auto f = with_faults({Fault{Fault::Kind::NoiseBurst, Signal::Road, 0.2005, 1.0, 1.0e-3},
                                Fault{Fault::Kind::NoiseBurst, Signal::Chassis, 0.2005, 1.0, 1.0e-4}});
    const auto& r = reference();
    double road2 = 0, cnt2 = 0;
    int n = 0;
    for (int k = 0; k < kTicks; ++k) {
        const auto u = static_cast<std::size_t>(k);
        const double dr = f[u].eng.x_road - r[u].eng.x_road;
        const double dc = static_cast<double>(static_cast<std::int32_t>(f[u].raw.counter[0] - r[u].raw.counter[0]));
        if (in(k, 201, 1200)) {
            road2 += dr * dr;
            cnt2 += dc * dc;
            ++n;
        } else {
            REQUIRE(dr == 0.0);
            REQUIRE(dc == 0.0);
        }
    }
    REQUIRE(n == 1000);
    CHECK(std::sqrt(road2 / n) == Approx(1.0e-3).epsilon(0.10));
    CHECK(std::sqrt(cnt2 / n) == Approx(10.0).epsilon(0.10));
}

TEST_CASE("ValveStuck: the plant keeps the last value while writes go on", "[sim_faults]") {
    const auto f = with_faults({Fault{Fault::Kind::ValveStuck, Signal::Chassis, 0.2005, 0.1, 0}});
    const auto& r = reference();
    for (int k = 0; k < kTicks; ++k) {
        const auto u = static_cast<std::size_t>(k);
        if (in(k, 201, 300)) REQUIRE(f[u].valve == r[200].valve);  // held at tick 200's write
        else REQUIRE(f[u].valve == r[u].valve);                      // follows the writes
    }
    CHECK(r[250].valve != r[200].valve);  // the commands did change meanwhile
    // Until the fault the runs agree; the held valve then changes the plant's course.
    CHECK(f[200].raw.counter[0] == r[200].raw.counter[0]);
    CHECK(f[400].raw.counter[0] != r[400].raw.counter[0]);
}

namespace {
struct SleepLog {
    std::vector<double> seconds;
    std::vector<double> at;
    const SimDaq* daq = nullptr;
    static void sleep(void* ctx, double s) {
        auto* self = static_cast<SleepLog*>(ctx);
        self->seconds.push_back(s);
        self->at.push_back(self->daq->time());
    }
};
}  // namespace

TEST_CASE("LateTick makes one read sleep its magnitude, once", "[sim_faults]") {
    SimDaqConfig c = suspd::test::bench_config();
    c.faults = {Fault{Fault::Kind::LateTick, Signal::Chassis, 0.2005, 0.1, 0.005}};
    SimDaq daq(c, suspd::test::sine_road());
    SleepLog log;
    log.seconds.reserve(4);
    log.at.reserve(4);
    log.daq = &daq;
    daq.set_sleeper(&SleepLog::sleep, &log);
    const auto f = suspd::test::run(daq, suspd::test::bench_map(), kTicks);
    REQUIRE(log.seconds.size() == 1);
    CHECK(log.seconds[0] == 0.005);
    CHECK(log.at[0] == Approx(0.201).margin(1e-12));  // the first read inside the window
    // The data are those of the reference run: lateness is a timing fault only.
    const auto& r = reference();
    for (std::size_t k = 0; k < f.size(); ++k) REQUIRE(f[k].raw.counter[0] == r[k].raw.counter[0]);

    // The real sleeper blocks for it (not timed here: only that it returns and the run goes on).
    SimDaqConfig c2 = suspd::test::bench_config();
    c2.faults = {Fault{Fault::Kind::LateTick, Signal::Chassis, 0.0005, 0.1, 0.001}};
    const auto g = suspd::test::run(c2, suspd::test::bench_map(), 10);
    CHECK(g[9].status == Status::Ok);
}
