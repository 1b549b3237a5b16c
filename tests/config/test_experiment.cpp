// Experiment files (config/experiments/): the shipped ones say what the paper's Section 5
// says, and every mistake is refused with file:line:col, the key and the allowed range.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "suspd/config/experiment.hpp"
#include "test_util.hpp"

using namespace suspd;
using control::ControllerKind;
using suspd_test::config_error_of;

namespace fs = std::filesystem;

namespace {
const std::string kDir = "suspd-experiment-tests";

std::string write(const std::string& name, const std::string& text) { return suspd_test::write_file(kDir, name, text); }

// The largest |zr| of `road` over [0, t_end] at 1 ms steps, and the last time it is not 0.
struct Extent {
    double peak = 0.0, last_nonzero = -1.0;
};
Extent extent(const config::RoadSpec& spec, double t_end) {
    const auto road = config::make_road(spec);
    Extent e;
    for (int k = 0; k * 1e-3 <= t_end; ++k) {
        const double t = k * 1e-3, z = road->zr(t);
        e.peak = std::max(e.peak, std::abs(z));
        if (z != 0.0) e.last_nonzero = t;
    }
    return e;
}

const std::vector<ControllerKind> kPaperOrder{ControllerKind::Passive, ControllerKind::Smc, ControllerKind::SmcNdob};
}  // namespace

TEST_CASE("config/experiment: both paper experiments ship and resolve by name") {
    const auto names = config::experiment_names();
    CHECK(std::find(names.begin(), names.end(), "paper-exp-sin") != names.end());
    CHECK(std::find(names.begin(), names.end(), "paper-exp-bump") != names.end());
    const std::string file = suspd_test::source_dir() + "/config/experiments/paper-exp-sin.yaml";
    CHECK(config::resolve_experiment("paper-exp-sin") == file);
    CHECK(config::resolve_experiment(file) == file);
    const std::string msg = config_error_of([] { (void)config::resolve_experiment("paper-exp-zigzag"); });
    CHECK_THAT(msg, Catch::StartsWith("unknown experiment 'paper-exp-zigzag'; known: ") &&
                        Catch::Contains("paper-exp-bump") && Catch::Contains("paper-exp-sin"));
    CHECK(config_error_of([] { (void)config::resolve_experiment("no/such.yaml"); }) ==
          "no/such.yaml: no such experiment file");
}

TEST_CASE("config/experiment: paper-exp-sin is Section 5.2.1's 0.01 m sine at 0.5 Hz") {
    const config::ExperimentSpec ex = config::load_experiment("paper-exp-sin");
    CHECK(ex.name == "paper-exp-sin");
    CHECK(ex.road.type == "sine");
    CHECK(ex.road_label == "sine");
    CHECK(ex.road.sine.amplitude == 0.01);
    CHECK(ex.road.sine.freq == 0.5);
    CHECK(ex.controllers == kPaperOrder);
    CHECK(ex.duration_s == 20.0);
    CHECK(ex.duration_s * ex.road.sine.freq >= 5.0);  // several periods per controller
    CHECK(ex.settle_s == 5.0);
    CHECK(ex.ramp_s == -1.0);  // the channel map's
    CHECK(ex.repetitions == 1);
    CHECK(ex.gains_file.empty());  // the daemon's
    CHECK(extent(ex.road, ex.duration_s).peak == Approx(0.01).epsilon(1e-3));
    CHECK_THAT(ex.text, Catch::Contains("amplitude: 0.01") && Catch::Contains("name: paper-exp-sin"));
}

TEST_CASE("config/experiment: paper-exp-bump is Eq. (48) compressed to 0.01 m, whole in each segment") {
    const config::ExperimentSpec ex = config::load_experiment("paper-exp-bump");
    CHECK(ex.name == "paper-exp-bump");
    CHECK(ex.road_label == "bump");
    CHECK(ex.road.bump.scale == 0.1);
    CHECK(ex.road.bump.rough);
    CHECK(ex.controllers == kPaperOrder);
    CHECK(ex.settle_s == 5.0);
    CHECK(ex.repetitions == 1);
    // Eq. (48) at scale 1 peaks at 0.0999 m (t = 5 s): 0.00999 m here, the bump and dip whole
    // (they end at 11.5 s) well before the window closes; d(t) adds up to 0.004 m on top.
    config::RoadSpec bump_only = ex.road;
    bump_only.bump.rough = false;
    const Extent e = extent(bump_only, ex.duration_s);
    CHECK(e.peak == Approx(0.00999).epsilon(1e-6));
    CHECK(e.last_nonzero == Approx(11.5).margin(2e-3));
    CHECK(ex.duration_s >= e.last_nonzero + 3.0);
    const Extent rough = extent(ex.road, ex.duration_s);
    CHECK(rough.peak == Approx(0.0134).margin(1e-4));
}

TEST_CASE("config/experiment: every key is read, with its default when absent") {
    const std::string f = write("minimal.yaml", "road:\n  type: bump\n  scale: 0.05\n");
    const config::ExperimentSpec ex = config::load_experiment(f);
    CHECK(ex.name == "minimal");  // the file's stem
    CHECK(ex.file == f);
    CHECK(ex.road.bump.scale == 0.05);
    CHECK(ex.controllers == kPaperOrder);
    CHECK(ex.duration_s == 15.0);
    CHECK(ex.settle_s == 5.0);
    CHECK(ex.ramp_s == -1.0);
    CHECK(ex.repetitions == 1);

    const std::string g = write("full.yaml",
                                "name: mine\nroad:\n  type: iso8608\n  class: C\n  speed: 5\n"
                                "controllers: [smc-ndob, passive, smc-ndob]\nduration: 30\nsettle: 0\n"
                                "ramp: 1.5\nrepetitions: 4\n");
    const config::ExperimentSpec full = config::load_experiment(g);
    CHECK(full.name == "mine");
    CHECK(full.road_label == "iso8608");
    CHECK(full.road.iso.road_class == 'C');
    CHECK(full.road.iso.speed == 5.0);
    // Duplicates are kept, in order.
    CHECK(full.controllers ==
          std::vector<ControllerKind>{ControllerKind::SmcNdob, ControllerKind::Passive, ControllerKind::SmcNdob});
    CHECK(full.duration_s == 30.0);
    CHECK(full.settle_s == 0.0);
    CHECK(full.ramp_s == 1.5);
    CHECK(full.repetitions == 4);
    // The random road is tabulated over a segment: its window and both ramps.
    CHECK(full.road.iso.table_duration == Approx(30.0 + 2 * 1.5 + 1.0));
    // `ramp: ~` is the same as no ramp: the channel map's.
    CHECK(config::load_experiment(write("ramp-null.yaml", "road:\n  type: sine\nramp: ~\n")).ramp_s == -1.0);
}

TEST_CASE("config/experiment: a bad value names file:line:col, the key and the allowed range") {
    struct Case {
        const char* line;     // line 3 of the file, after a sine road
        const char* message;  // after "FILE:3:"
    };
    const Case cases[] = {
        {"duration: 0", "11: duration: 0 is out of range; allowed (0, 3600] s"},
        {"duration: 3601", "11: duration: 3601 is out of range; allowed (0, 3600] s"},
        {"duration: long", "11: duration: 'long' is not a number; allowed (0, 3600] s"},
        {"settle: -1", "9: settle: -1 is out of range; allowed [0, 600] s"},
        {"settle: 601", "9: settle: 601 is out of range; allowed [0, 600] s"},
        {"ramp: 61", "7: ramp: 61 is out of range; allowed [0, 60] s"},
        // -1 is what "absent" becomes, not a value to write.
        {"ramp: -1", "7: ramp: -1 is out of range; allowed [0, 60] s"},
        {"repetitions: 0", "14: repetitions: 0 is out of range; allowed an integer in [1, 100]"},
        {"repetitions: 101", "14: repetitions: 101 is out of range; allowed an integer in [1, 100]"},
        {"repetitions: 1.5", "14: repetitions: '1.5' is not an integer in [1, 100]"},
        {"controllers: [passive, lqr]", "14: controllers: 'lqr' is not a controller; allowed: passive, smc, smc-ndob"},
        {"controllers: []", "14: controllers: an experiment needs at least one controller"},
        {"controllers: {a: 1}", "14: controllers: expected a list of words"},
        {"name: \"\"", "7: name: must not be empty (it names the segments' marks)"},
        {"gains_file: \"\"", "13: gains_file: must name a gains file (leave the key out for the daemon's gains)"},
        {"repetition: 2",
         "1: repetition: unknown key (did you mean 'repetitions'?); allowed here: name, road, controllers, "
         "duration, settle, ramp, repetitions, gains_file"},
    };
    int i = 0;
    for (const Case& c : cases) {
        const std::string f =
            write("bad-" + std::to_string(i++) + ".yaml", std::string("road:\n  type: sine\n") + c.line + "\n");
        INFO(c.line);
        CHECK(config_error_of([&] { (void)config::load_experiment(f); }) == f + ":3:" + c.message);
    }
}

TEST_CASE("config/experiment: the road is the scenario schema, and required") {
    const std::string none = write("no-road.yaml", "duration: 10\n");
    CHECK(config_error_of([&] { (void)config::load_experiment(none); }) ==
          none + ":1:1: road: an experiment names its road (type: sine | bump | iso8608 | csv)");
    const std::string type = write("road-type.yaml", "road:\n  type: zigzag\n");
    CHECK(config_error_of([&] { (void)config::load_experiment(type); }) ==
          type + ":2:9: road.type: 'zigzag' is not allowed; allowed: sine, bump, iso8608, csv");
    const std::string amp = write("road-amp.yaml", "road:\n  type: sine\n  amplitude: -0.01\n");
    CHECK(config_error_of([&] { (void)config::load_experiment(amp); }) ==
          amp + ":3:14: road.amplitude: -0.01 is out of range; allowed >= 0 m");
    const std::string typo = write("road-typo.yaml", "road:\n  type: sine\n  amplitud: 0.01\n");
    CHECK_THAT(config_error_of([&] { (void)config::load_experiment(typo); }),
               Catch::StartsWith(typo + ":3:3: road.amplitud: unknown key (did you mean 'amplitude'?)"));
    const std::string scalar = write("road-scalar.yaml", "road: bump\n");
    CHECK(config_error_of([&] { (void)config::load_experiment(scalar); }) ==
          scalar + ":1:7: road: expected a mapping of keys");
    const std::string list = write("top-list.yaml", "- road\n");
    CHECK(config_error_of([&] { (void)config::load_experiment(list); }) ==
          list + ":1:1: top level: expected a mapping of keys");
}

TEST_CASE("config/experiment: a csv road is relative to the file, and must exist at load") {
    const fs::path dir = fs::temp_directory_path() / kDir / "csv";
    fs::create_directories(dir / "roads");
    suspd_test::write_file(kDir + "/csv/roads", "r.csv", "t,zr\n0,0\n1,0.005\n2,0\n");
    const std::string f =
        suspd_test::write_file(kDir + "/csv", "exp.yaml", "road:\n  type: csv\n  file: roads/r.csv\n");
    const config::ExperimentSpec ex = config::load_experiment(f);
    CHECK(ex.road_label == "csv");
    CHECK(ex.road.csv == (dir / "roads" / "r.csv").string());
    CHECK_THAT(ex.text, Catch::Contains("file: " + ex.road.csv));
    const std::string lost =
        suspd_test::write_file(kDir + "/csv", "lost.yaml", "road:\n  type: csv\n  file: roads/none.csv\n");
    CHECK(config_error_of([&] { (void)config::load_experiment(lost); }) ==
          lost + ":3:9: road.file: " + (dir / "roads" / "none.csv").string() + ": cannot open file");
}

TEST_CASE("config/experiment: gains_file is relative to the experiment, made absolute, and checked") {
    const fs::path dir = fs::temp_directory_path() / kDir / "gains-rel";
    fs::create_directories(dir / "sub");
    const std::string gains = suspd_test::write_file(kDir + "/gains-rel", "mine.yaml", "lambda: 12\n");
    const std::string f = suspd_test::write_file(kDir + "/gains-rel/sub", "exp.yaml",
                                                 "road:\n  type: sine\ngains_file: ../mine.yaml\n");
    const config::ExperimentSpec ex = config::load_experiment(f);
    CHECK(ex.gains_file == gains);
    CHECK(fs::path(ex.gains_file).is_absolute());
    // The text keeps the resolved path: loaded from elsewhere it names the same file.
    CHECK_THAT(ex.text, Catch::Contains("gains_file: " + gains));
    CHECK(config::load_experiment(write("copied.yaml", ex.text)).gains_file == gains);

    const std::string lost = suspd_test::write_file(kDir + "/gains-rel/sub", "lost.yaml",
                                                    "road:\n  type: sine\ngains_file: nope.yaml\n");
    CHECK(config_error_of([&] { (void)config::load_experiment(lost); }) ==
          lost + ":3:13: gains_file: '" + (dir / "sub" / "nope.yaml").string() + "': no such file");
    // A gains file that does not load is refused at load, with its own file:line.
    const std::string bad = suspd_test::write_file(kDir + "/gains-rel", "bad.yaml", "lambda: -1\n");
    const std::string uses = suspd_test::write_file(kDir + "/gains-rel", "uses-bad.yaml",
                                                    "road:\n  type: sine\ngains_file: bad.yaml\n");
    CHECK(config_error_of([&] { (void)config::load_experiment(uses); }) ==
          bad + ":1:9: lambda: -1 is out of range; allowed (0, 200] 1/s");
}

TEST_CASE("config/experiment: --set overrides apply last, are validated, and go into the text") {
    const config::ExperimentSpec ex = config::load_experiment(
        "paper-exp-sin", {{"duration", "30"}, {"controllers", "smc-ndob,passive"}, {"road.amplitude", "0.005"},
                          {"repetitions", "3"}, {"ramp", "1"}, {"name", "short"}});
    CHECK(ex.duration_s == 30.0);
    CHECK(ex.controllers == std::vector<ControllerKind>{ControllerKind::SmcNdob, ControllerKind::Passive});
    CHECK(ex.road.sine.amplitude == 0.005);
    CHECK(ex.road.sine.freq == 0.5);  // the file's, untouched
    CHECK(ex.repetitions == 3);
    CHECK(ex.ramp_s == 1.0);
    CHECK(ex.name == "short");
    // The text is the effective experiment: loaded back it gives the same values.
    const config::ExperimentSpec again = config::load_experiment(write("effective.yaml", ex.text));
    CHECK(again.duration_s == 30.0);
    CHECK(again.controllers == ex.controllers);
    CHECK(again.road.sine.amplitude == 0.005);
    CHECK(again.repetitions == 3);
    CHECK(again.ramp_s == 1.0);
    CHECK(again.name == "short");

    CHECK(config_error_of([] { (void)config::load_experiment("paper-exp-sin", {{"settle", "-2"}}); }) ==
          "(--set) settle: -2 is out of range; allowed [0, 600] s");
    CHECK_THAT(config_error_of([] { (void)config::load_experiment("paper-exp-bump", {{"sette", "1"}}); }),
               Catch::StartsWith("(--set) sette: unknown key (did you mean 'settle'?)"));
    CHECK(config_error_of([] { (void)config::load_experiment("paper-exp-bump", {{"controllers", "lqr"}}); }) ==
          "(--set) controllers: 'lqr' is not a controller; allowed: passive, smc, smc-ndob");
}
