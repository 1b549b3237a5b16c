// `suspd identify`: recordings of the simulated bench made with known, perturbed plant
// parameters identify back to them; what a recording cannot show is reported as such; the
// plant file round-trips; bad input is refused with a reason.
#include <catch2/catch.hpp>

#include <fstream>

#include "daemon/temp_file.hpp"
#include "suspd/config/plant_file.hpp"
#include "suspd/offline/sim_run.hpp"
#include "suspd/tuning/identify.hpp"

using namespace suspd;

namespace {

// The bench's "truth" for these tests: a heavier chassis, a damper and a valve 20 % slower
// than a nominal 0.02 s lag. mass_amp 0: a bench's sprung mass does not change (d1 stays on
// unless a test says otherwise: it is a known input of a simulated run).
constexpr double kMs0 = 40.0, kCs = 300.0, kTau = 0.024;

void record(const std::string& path, const std::string& scenario, control::ControllerKind kind,
            std::vector<config::Override> sets, double duration) {
    sets.insert(sets.begin(), {{"plant.ms0", "40"}, {"plant.cs", "300"}, {"plant.tau_v", "0.024"},
                               {"plant.mass_amp", "0"}, {"duration", std::to_string(duration)},
                               {"control.controllers", control::to_string(kind)}});
    config::ScenarioOptions opt;
    opt.sets = sets;
    const config::Scenario sc = config::load_scenario(scenario, opt);
    daemon::RecordingWriter w;
    REQUIRE(w.open(path, daemon::sim_recording_header(sc, kind, sets), daemon::RecordingWriter::OpenMode::Truncate));
    daemon::SimRunExtras x;
    x.record = &w;
    const daemon::SimRunResult r = daemon::run_scenario(sc, kind, nullptr, x);
    REQUIRE_FALSE(r.plant_failed);
    REQUIRE(w.close());
}

const tuning::ParamEstimate& param(const tuning::IdentifyResult& r, const std::string& key) {
    for (const auto& p : r.params)
        if (p.key == key) return p;
    FAIL("no parameter " << key);
    return r.params.front();
}

tuning::IdentifyResult fit(const std::vector<std::string>& files, std::vector<std::string> params,
                           const std::string& holdout = "") {
    std::vector<tuning::IdentifyData> recs;
    for (const auto& f : files) recs.push_back(tuning::load_identify_data(f));
    tuning::IdentifyOptions opt;
    opt.params = std::move(params);
    std::optional<tuning::IdentifyData> h;
    if (!holdout.empty()) h = tuning::load_identify_data(holdout);
    return tuning::identify(recs, h ? &*h : nullptr, opt);
}

void check_recovered(const tuning::IdentifyResult& r, double tol) {
    const auto& ms0 = param(r, "ms0");
    const auto& cs = param(r, "cs");
    const auto& tau = param(r, "tau_v");
    INFO("ms0 " << ms0.value << " +- " << ms0.uncertainty << ", cs " << cs.value << " +- " << cs.uncertainty
                << ", tau_v " << tau.value << " +- " << tau.uncertainty << ", evaluations " << r.evaluations);
    CHECK(r.ok);
    CHECK(ms0.identifiable);
    CHECK(cs.identifiable);
    CHECK(tau.identifiable);
    CHECK(ms0.value == Approx(kMs0).epsilon(tol));
    CHECK(cs.value == Approx(kCs).epsilon(tol));
    CHECK(tau.value == Approx(kTau).epsilon(tol));
    // An uncertainty that means something: positive, and small against the value.
    for (const auto* p : {&ms0, &cs, &tau}) {
        CHECK(p->uncertainty > 0.0);
        CHECK(p->uncertainty < 0.1 * p->value);
    }
}

}  // namespace

TEST_CASE("identify: an SMC-NDOB run with ideal sensors identifies ms0, cs and tau_v back to the truth") {
    test::TempFile f("identify-ideal");
    record(f.path, "paper-bump", control::ControllerKind::SmcNdob, {}, 6.0);
    const tuning::IdentifyResult r = fit({f.path}, {"ms0", "cs", "tau_v"});
    check_recovered(r, 0.01);
    CHECK(r.fit.x1.vaf > 99.9);
    CHECK(r.fit.x3.vaf > 99.9);
    CHECK(r.fit.acc.vaf > 99.9);
    CHECK(r.fit.acc.nrmse < 0.02);
    // The prior (Table 1) fits far worse.
    CHECK(r.prior_fit.acc.nrmse > 5 * r.fit.acc.nrmse);
}

TEST_CASE("identify: with bench sensor noise and the accelerometer's AC coupling, within a few percent, and on a hold-out") {
    test::TempFile f("identify-bench"), h("identify-holdout");
    record(f.path, "paper-bump", control::ControllerKind::SmcNdob, {{"sensors.level", "bench"}, {"plant.d1_amp", "0"}}, 6.0);
    record(h.path, "paper-sin", control::ControllerKind::SmcNdob, {{"sensors.level", "bench"}, {"sensors.seed", "7"}}, 4.0);
    const tuning::IdentifyData d = tuning::load_identify_data(f.path);
    CHECK(d.accel.corner_hz == 0.5);  // from the recorded scenario's sensor level
    const tuning::IdentifyResult r = fit({f.path}, {"ms0", "cs", "tau_v"}, h.path);
    check_recovered(r, 0.03);
    REQUIRE(r.holdout);
    CHECK(r.holdout->x1.vaf > 99.0);
    CHECK(r.holdout->acc.vaf > 90.0);
}

TEST_CASE("identify: a passive run (constant valve) says tau_v and kin cannot be identified, and still finds ms0 and cs") {
    test::TempFile f("identify-passive");
    record(f.path, "paper-bump", control::ControllerKind::Passive, {}, 6.0);
    const tuning::IdentifyResult r = fit({f.path}, {"ms0", "cs", "tau_v", "kin"});
    CHECK(r.ok);
    for (const char* k : {"tau_v", "kin"}) {
        const auto& p = param(r, k);
        CHECK_FALSE(p.identifiable);
        CHECK(p.value == p.prior);  // left at its prior
        CHECK(p.reason.find("constant") != std::string::npos);
    }
    CHECK(param(r, "ms0").identifiable);
    CHECK(param(r, "ms0").value == Approx(kMs0).epsilon(0.01));
    CHECK(param(r, "cs").value == Approx(kCs).epsilon(0.01));
    const std::string json = tuning::identify_json(r, {tuning::load_identify_data(f.path)});
    CHECK(json.find("\"unidentifiable\":[{\"param\":\"tau_v\"") != std::string::npos);
}

TEST_CASE("identify: a slew limit is found when it binds, and reported as not identified when there is none") {
    test::TempFile with("identify-slew"), without("identify-noslew");
    record(with.path, "paper-bump", control::ControllerKind::SmcNdob, {{"plant.slew", "15"}}, 5.0);
    record(without.path, "paper-bump", control::ControllerKind::SmcNdob, {}, 5.0);
    const tuning::IdentifyResult a = fit({with.path}, {"ms0", "cs", "tau_v", "slew"});
    CHECK(param(a, "slew").identifiable);
    CHECK(param(a, "slew").value == Approx(15.0).epsilon(0.02));
    CHECK(param(a, "tau_v").value == Approx(kTau).epsilon(0.02));
    const tuning::IdentifyResult b = fit({without.path}, {"ms0", "cs", "tau_v", "slew"});
    CHECK_FALSE(param(b, "slew").identifiable);
    CHECK(param(b, "slew").value == 0.0);  // the prior: no limit
    CHECK(param(b, "tau_v").identifiable);
}

TEST_CASE("identify: a recording too short, or with a still road and a constant valve, identifies nothing") {
    test::TempFile f("identify-still");
    record(f.path, "paper-sin", control::ControllerKind::Passive,
           {{"road.amplitude", "0"}, {"plant.d1_amp", "0"}}, 1.0);
    tuning::IdentifyResult r = fit({f.path}, {"ms0", "cs"});
    CHECK_FALSE(r.ok);
    for (const auto& p : r.params) {
        CHECK_FALSE(p.identifiable);
        CHECK(p.reason.find("nothing is excited") != std::string::npos);
        CHECK(p.value == p.prior);
    }

    test::TempFile g("identify-short");
    record(g.path, "paper-bump", control::ControllerKind::SmcNdob, {}, 0.05);
    r = fit({g.path}, {"ms0", "cs", "tau_v"});
    CHECK_FALSE(r.ok);
    for (const auto& p : r.params) CHECK(p.reason.find("too short") != std::string::npos);
}

TEST_CASE("identify: the plant file it writes round-trips through load_plant_file and drives a scenario") {
    test::TempFile f("identify-file"), pf("identify-plant");
    record(f.path, "paper-bump", control::ControllerKind::SmcNdob, {}, 6.0);
    const std::vector<tuning::IdentifyData> recs{tuning::load_identify_data(f.path)};
    tuning::IdentifyOptions opt;
    opt.params = {"ms0", "cs", "tau_v"};
    const tuning::IdentifyResult r = tuning::identify(recs, nullptr, opt);
    REQUIRE(r.ok);
    {
        std::ofstream o(pf.path);
        o << config::plant_file_text(r.plant, opt.params, tuning::identify_plant_comment(r, recs));
    }
    const config::PlantValues v = config::load_plant_file(pf.path);
    REQUIRE(v.values.size() == 3);
    for (const auto& [k, x] : v.values) CHECK(x == param(r, k).value);  // exact: shortest round-trip text
    config::ScenarioOptions so;
    so.plant_file = pf.path;
    so.sets = {{"duration", "1"}, {"control.controllers", "smc-ndob"}};
    const config::Scenario sc = config::load_scenario("paper-bump", so);
    CHECK(sc.plant.ms0 == param(r, "ms0").value);
    CHECK(sc.plant.tau_v == param(r, "tau_v").value);
    CHECK_FALSE(daemon::run_scenario(sc, control::ControllerKind::SmcNdob, nullptr).plant_failed);
}

TEST_CASE("identify: bad input is refused with the cause") {
    test::TempFile junk("identify-junk"), f("identify-ok");
    {
        std::ofstream o(junk.path);
        o << "t,zr\n0,0\n";
    }
    try {
        tuning::load_identify_data(junk.path);
        FAIL("a CSV file loaded as a recording");
    } catch (const tuning::IdentifyInputError& e) {
        CHECK(std::string(e.what()).find(junk.path) != std::string::npos);
        CHECK(std::string(e.what()).find("magic") != std::string::npos);
    }
    CHECK_THROWS_AS(tuning::load_identify_data(junk.path + "-missing"), tuning::IdentifyInputError);

    record(f.path, "paper-bump", control::ControllerKind::SmcNdob, {}, 0.5);
    try {
        fit({f.path}, {"ms0", "bogus"});
        FAIL("an unknown key was accepted");
    } catch (const tuning::IdentifyInputError& e) {
        CHECK(std::string(e.what()).find("unknown plant parameter 'bogus'") != std::string::npos);
    }
    CHECK_THROWS_AS(fit({f.path}, {"mass_amp"}), tuning::IdentifyInputError);  // a run condition, not the bench
    CHECK_THROWS_AS(fit({f.path}, {"ms0", "ms0"}), tuning::IdentifyInputError);
}
