// ValveStage: the one output stage of every backend. It must reproduce, bit for bit, the clamp
// and slew code ComediDaq::write and SimDaq::write each carried before (kept here verbatim
// as the reference), fed back the way each backend feeds it (exact volts, or the DAC's).
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "no_alloc.hpp"
#include "suspd/drivers/daq.hpp"
#include "suspd/drivers/valve_stage.hpp"
#include "suspd/sim/sensors.hpp"

using namespace suspd::drivers;

namespace {

// The formula of ComediDaq/SimDaq before the ValveStage (write(), and safe() for non-finite).
struct OldStage {
    double v_min, v_max, safe_v, max_step, last_v = 0.0;
    OldStage(const ValveChannel& v, double rate)
        : v_min(v.v_min), v_max(v.v_max), safe_v(v.safe_v), max_step(v.slew_v_per_s > 0.0 ? v.slew_v_per_s / rate : 0.0) {}
    double command(double valve_volts) const {
        if (!std::isfinite(valve_volts)) return safe_v;  // write() called safe()
        double v = valve_volts < v_min ? v_min : (valve_volts > v_max ? v_max : valve_volts);
        if (max_step > 0.0) {
            if (v > last_v + max_step) v = last_v + max_step;
            if (v < last_v - max_step) v = last_v - max_step;
        }
        return v;
    }
};

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Commands that reach every branch: in range, beyond either end, at the ends, tiny and huge
// steps, non-finite, subnormal.
double random_command(std::mt19937_64& g, const ValveChannel& v) {
    std::uniform_real_distribution<double> wide(v.v_min - 5.0, v.v_max + 5.0);
    std::uniform_real_distribution<double> small(-1e-3, 1e-3);
    switch (g() % 12) {
        case 0: return std::numeric_limits<double>::quiet_NaN();
        case 1: return (g() & 1) ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
        case 2: return (g() & 1) ? v.v_min : v.v_max;
        case 3: return v.bias_v + small(g);
        case 4: return (g() & 1) ? 1e300 : -1e300;
        case 5: return std::numeric_limits<double>::denorm_min();
        default: return wide(g);
    }
}

struct Case {
    ValveChannel valve;
    double rate;
};

std::vector<Case> cases() {
    return {
        {ValveChannel{0, 0, 0.0, 10.0, 5.0, 5.0, 0.0}, 1000.0},     // config/bench.yaml
        {ValveChannel{0, 0, 0.0, 10.0, 0.0, 5.0, 100.0}, 1000.0},   // slew-limited
        {ValveChannel{0, 0, 0.0, 10.0, 5.0, 5.0, 2500.0}, 333.3},   // odd rate
        {ValveChannel{1, 0, -10.0, 10.0, 0.0, 0.0, 1e-3}, 10000.0}, // a tiny step
        {ValveChannel{0, 0, 2.0, 8.0, 3.0, 5.0, 50.0}, 100.0},
    };
}

}  // namespace

TEST_CASE("valve stage: bit-identical to the old formula, fed back as ComediDaq does", "[valve_stage]") {
    std::mt19937_64 g(2021);
    long n = 0;
    for (const Case& c : cases()) {
        OldStage old(c.valve, c.rate);
        ValveStage st(c.valve, c.rate);
        for (int k = 0; k < 200000; ++k) {
            const bool safe = g() % 50 == 0;
            const double x = random_command(g, c.valve);
            const double want = safe ? old.safe_v : old.command(x);
            const double got = safe ? st.safe() : st.command(x);
            REQUIRE(bits(got) == bits(want));
            if (g() % 20 != 0) {  // a failed write records nothing (both backends)
                old.last_v = want;
                st.written(got);
            }
            REQUIRE(bits(st.last()) == bits(old.last_v));
            ++n;
        }
    }
    CHECK(n == 1000000);
}

TEST_CASE("valve stage: bit-identical to the old formula, fed back through the DAC as SimDaq does", "[valve_stage]") {
    const suspd::sim::Converter dac(16, -10.0, 10.0);  // SimDaq's AO
    std::mt19937_64 g(509);
    for (const Case& c : cases()) {
        OldStage old(c.valve, c.rate);
        ValveStage st(c.valve, c.rate);
        for (int k = 0; k < 200000; ++k) {
            const bool safe = g() % 50 == 0;
            const double x = random_command(g, c.valve);
            const double want = dac.volts(dac.code(safe ? old.safe_v : old.command(x)));
            const double got = dac.volts(dac.code(safe ? st.safe() : st.command(x)));
            REQUIRE(bits(got) == bits(want));
            old.last_v = want;
            st.written(got);
        }
    }
}

TEST_CASE("valve stage: clamp, slew, safe and clamped()", "[valve_stage]") {
    ValveStage st(ValveChannel{0, 0, 0.0, 10.0, 5.0, 5.0, 100.0}, 1000.0);  // 0.1 V per write
    CHECK(st.safe_v() == 5.0);
    CHECK(st.max_step() == Approx(0.1));
    st.written(st.safe());
    CHECK(st.command(7.0) == Approx(5.1));  // slew-limited, not clamped
    CHECK_FALSE(st.clamped());
    CHECK(st.last() == 5.0);  // command() alone records nothing
    st.written(9.95);
    CHECK(st.command(12.0) == 10.0);  // clamped to v_max, within one step
    CHECK(st.clamped());
    CHECK(st.command(10.0) == 10.0);  // at the limit is not beyond it
    CHECK_FALSE(st.clamped());
    CHECK(st.command(-1.0) == Approx(9.85));  // clamped to 0 V, then slew-limited
    CHECK(st.clamped());
    CHECK(st.command(std::numeric_limits<double>::quiet_NaN()) == 5.0);  // safe, not slew-limited
    CHECK_FALSE(st.clamped());
    (void)st.command(-1.0);
    CHECK(st.safe() == 5.0);
    CHECK_FALSE(st.clamped());

    const ValveStage none;  // the default: 0-10 V, safe 0 V, no slew
    CHECK(none.v_min() == 0.0);
    CHECK(none.v_max() == 10.0);
    CHECK(none.max_step() == 0.0);
    CHECK_THROWS_AS(ValveStage(ValveChannel{}, 0.0), DaqError);
    CHECK_THROWS_AS(ValveStage(ValveChannel{}, std::numeric_limits<double>::quiet_NaN()), DaqError);
}

TEST_CASE("valve stage: command, safe and written do not allocate", "[valve_stage][rt]") {
    ValveStage st(ValveChannel{0, 0, 0.0, 10.0, 5.0, 5.0, 100.0}, 1000.0);
    double sum = 0.0;
    suspd::test::NoAllocScope guard;
    for (int k = 0; k < 10000; ++k) {
        const double v = (k % 7 == 0) ? st.safe() : st.command(0.01 * (k % 1500) - 2.0);
        st.written(v);
        sum += v + (st.clamped() ? 1.0 : 0.0);
    }
    REQUIRE(guard.allocations() == 0);
    CHECK(std::isfinite(sum));
}
