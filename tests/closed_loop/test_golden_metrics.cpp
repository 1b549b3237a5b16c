// Golden metrics: short scenario runs pinned to the values the simulation gave before it was
// optimised for speed, at 1e-6 relative. A faster plant, road, sensor model, estimator,
// pipeline or metric that changed the physics (not just the last bits of rounding) fails here.
// To re-record after a deliberate change of the model: `suspd sim --scenario S --set
// duration=N [--set ...] --controller C --json`, and copy the numbers.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "suspd/config/scenario.hpp"
#include "suspd/offline/sim_run.hpp"

using namespace suspd;
using control::ControllerKind;

namespace {

struct Golden {
    const char* scenario;
    std::vector<config::Override> sets;  // --set key=value
    ControllerKind kind;
    control::Metrics m;  // field order of control::Metrics
};

// |got - want| <= 1e-6 |want|; a golden 0 (no saturation, no lift-off) must stay 0.
bool close(double got, double want) { return std::fabs(got - want) <= 1e-6 * std::fabs(want); }

void check(const Golden& g) {
    config::ScenarioOptions o;
    o.sets = g.sets;
    const config::Scenario sc = config::load_scenario(g.scenario, o);
    const auto r = daemon::run_scenario(sc, g.kind, nullptr);
    REQUIRE_FALSE(r.plant_failed);
    REQUIRE(r.fault.empty());
    const control::Metrics& m = r.metrics;
    INFO(g.scenario << " " << control::to_string(g.kind));
#define SUSPD_GOLDEN(f) CHECK(close(m.f, g.m.f))
    SUSPD_GOLDEN(peak_acc);
    SUSPD_GOLDEN(rms_acc);
    SUSPD_GOLDEN(rms_acc_w);
    SUSPD_GOLDEN(peak_x1);
    SUSPD_GOLDEN(peak_rsd);
    SUSPD_GOLDEN(peak_rtf);
    SUSPD_GOLDEN(sat_frac);
    SUSPD_GOLDEN(liftoff_frac);
    SUSPD_GOLDEN(crest_factor);
    SUSPD_GOLDEN(mtvv);
    SUSPD_GOLDEN(vdv);
#undef SUSPD_GOLDEN
}

}  // namespace

TEST_CASE("golden metrics: paper-bump, 5 s (ideal sensors, the bump's rise)") {
    check({"paper-bump", {{"duration", "5"}}, ControllerKind::Passive,
           {8.268941802558624, 3.160302868655888, 3.172916448395234, 0.022267584025134235, 0.09086562557493426, 0.8397751911939297, 0.0, 0.0, 2.419176666645103, 4.58241100528218, 5.844613402074146}});
    check({"paper-bump", {{"duration", "5"}}, ControllerKind::Smc,
           {5.649089655775734, 0.7338263937833117, 0.693191743563886, 0.020462691243372595, 0.19126918812673777, 0.481266248677937, 0.0, 0.0, 7.493667428853673, 1.4450033621591876, 2.2623773949136874}});
    check({"paper-bump", {{"duration", "5"}}, ControllerKind::SmcNdob,
           {0.8322940306795547, 0.2995758866900547, 0.25889158591837685, 0.005852681024494444, 0.4011053756196363, 0.17659266193494041, 0.0, 0.0, 1.8568352571969067, 0.28939740813412784, 0.43928389954677033}});
}

TEST_CASE("golden metrics: paper-bump, 2 s, bench sensors (noise, AC coupling, 16-bit ADC)") {
    check({"paper-bump", {{"duration", "2"}, {"sensors.level", "bench"}}, ControllerKind::SmcNdob,
           {0.8495813568271713, 0.34246643567795054, 0.2962872357602306, 0.0022499294519367453, 0.06786709408071076, 0.17670789271585371, 0.0, 0.0, 1.6601300832046364, 0.3059396047145936, 0.3921245987405107}});
}

TEST_CASE("golden metrics: paper-bump, 2 s, regulator lag and slew") {
    check({"paper-bump", {{"duration", "2"}, {"plant.tau_v", "0.02"}, {"plant.slew", "50"}}, ControllerKind::SmcNdob,
           {1.6180083402383678, 0.3918552270224103, 0.31014230004347426, 0.002215874052497403, 0.063341818280145, 0.1911610160618816, 0.0, 0.0, 3.308995610312355, 0.32961926295718535, 0.4642624871619385}});
}

TEST_CASE("golden metrics: iso-b, 2 s (tabulated ISO 8608 road, bench sensors, damper)") {
    check({"iso-b", {{"duration", "2"}}, ControllerKind::SmcNdob,
           {5.738560499028829, 0.500119995466124, 0.3112060219011276, 0.004096365241552387, 0.23894956221210978, 1.2019139655067228, 0.0, 0.005152576288144072, 9.980991832244474, 0.43341077736491396, 0.9685861758757256}});
}

TEST_CASE("golden metrics: paper-sin, 2 s") {
    check({"paper-sin", {{"duration", "2"}}, ControllerKind::Smc,
           {1.5337163582548912, 0.42017699206756254, 0.353717573284023, 0.019503004500483905, 0.19581559192592196, 0.1873585969391417, 0.0, 0.0, 3.369919420984002, 0.4267029920675941, 0.620024640092795}});
}

