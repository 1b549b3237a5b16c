// The real-time paths of sim/ allocate nothing (the whole-heap counter of tests/support).
#include <catch2/catch.hpp>

#include <cstdint>

#include "no_alloc.hpp"
#include "suspd/sim/plant.hpp"
#include "suspd/sim/road.hpp"
#include "suspd/sim/sensors.hpp"

using namespace suspd::sim;

TEST_CASE("sim: 10000 plant steps and sensor samples allocate nothing", "[sim][no_alloc]") {
    PlantParams pp;
    pp.tau_v = 0.01;
    pp.slew_v_per_s = 50.0;
    Plant plant(pp);
    const auto bump = make_bump_road({});
    const auto iso = make_iso8608_road({});
    const auto sampled = make_sampled_road({0.0, 1.0, 2.0}, {0.0, 0.01, -0.01});
    const auto repeating = make_repeating_road(make_sine_road({}), 2.0);
    const SensorParams sp = sensor_level(SensorLevel::Bench);
    Accelerometer acc(sp, 1000.0);
    const Encoder enc(sp.encoder_m_per_count, +1, 0U);
    const Converter adc(sp.adc_bits, sp.adc_vmin, sp.adc_vmax);
    Rng rng(3);

    double sink = 0.0;
    std::uint64_t codes = 0;
    bool ok = true;
    suspd::test::NoAllocScope guard;
    for (int i = 0; i < 10000; ++i) {
        const double u = 5.0 + 2.0 * rng.uniform() - 1.0;
        ok = plant.step(u, 1e-4, *bump) && ok;
        if (i % 10 == 0) {
            const PlantOutputs& o = plant.outputs();
            codes += enc.counts(plant.state().x1) + enc.counts(plant.state().x3);
            codes += adc.code(acc.volts(o.acc)) + adc.code(o.zr / sp.road_m_per_volt);
            sink += adc.volts(static_cast<std::uint32_t>(codes & 0xFFFFU)) + rng.gaussian();
        }
        sink += iso->zr(i * 1e-3) + sampled->zr(i * 1e-3) + repeating->zr(i * 1e-3);
    }
    plant.reset();
    acc.reset();
    const std::size_t allocations = guard.allocations();
    REQUIRE(allocations == 0U);
    CHECK(ok);
    CHECK(std::isfinite(sink));
    CHECK(codes > 0U);
}
