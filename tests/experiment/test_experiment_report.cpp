// The report at the end of an experiment: paper-exp-bump on the simulated bench ranks the
// controllers as the simulation study (suspd sim --scenario paper-bump) does, and the report
// made live during the run is the one `suspd report` makes from the recording.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <functional>
#include <unistd.h>

#include "experiment_rig.hpp"
#include "suspd/config/scenario.hpp"
#include "suspd/offline/report_files.hpp"
#include "suspd/offline/sim_run.hpp"

using namespace suspd;

namespace {

struct Files {
    std::string rec;
    explicit Files(const std::string& name)
        : rec((std::filesystem::temp_directory_path() / ("suspd-exprep-" + std::to_string(::getpid()) + "-" + name))
                  .string()) {
        std::filesystem::remove(rec);
    }
    ~Files() {
        std::error_code ec;
        std::filesystem::remove(rec, ec);
        for (const char* ext : {".report.txt", ".report.json", ".report.png"})
            std::filesystem::remove(daemon::report_base_path(rec) + ext, ec);
    }
};

// Controllers in order of a figure, best (smallest) first: e.g. "smc-ndob smc passive".
template <class Get>
std::string ranking(const std::vector<std::string>& names, Get value) {
    std::vector<std::size_t> idx(names.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return value(a) < value(b); });
    std::string out;
    for (std::size_t i : idx) out += (out.empty() ? "" : " ") + names[i];
    return out;
}

}  // namespace

TEST_CASE("experiment report: paper-exp-bump ranks the controllers as the simulation study does") {
    const config::DaemonConfig cfg = test::sim_config();
    const config::ExperimentSpec spec = config::load_experiment("paper-exp-bump");
    Files f("bump.rec");
    const test::Run run = test::run(cfg, spec, f.rec);
    REQUIRE(std::string(run.result.end.end_reason) == "done");
    REQUIRE(run.result.report);
    const daemon::RecordingReport& rep = *run.result.report;
    REQUIRE(rep.experiment);
    const auto& ctl = rep.experiment->controllers;
    REQUIRE(ctl.size() == 3);

    // The simulation study: the paper's bump (0.02 m) from the plant's truth.
    const config::Scenario sc = config::load_scenario("paper-bump");
    const std::vector<daemon::SimRunResult> study = daemon::run_all(sc, "");
    REQUIRE(study.size() == 3);
    std::vector<std::string> names;
    for (const auto& c : ctl) names.push_back(c.controller);
    for (std::size_t i = 0; i < 3; ++i) REQUIRE(control::to_string(study[i].kind) == names[i]);

    using Pick = std::function<double(const daemon::ControllerSummary&)>;
    using PickSim = std::function<double(const control::Metrics&)>;
    const std::array<std::tuple<const char*, Pick, PickSim>, 5> measures{{
        {"peak_acc", [](const auto& c) { return *c.peak_acc.mean; }, [](const auto& m) { return m.peak_acc; }},
        {"rms_acc", [](const auto& c) { return *c.rms_acc.mean; }, [](const auto& m) { return m.rms_acc; }},
        {"rms_acc_w", [](const auto& c) { return *c.rms_acc_w.mean; }, [](const auto& m) { return m.rms_acc_w; }},
        {"peak_rsd", [](const auto& c) { return *c.peak_rsd.mean; }, [](const auto& m) { return m.peak_rsd; }},
        {"peak_rtf", [](const auto& c) { return *c.peak_rtf.mean; }, [](const auto& m) { return m.peak_rtf; }},
    }};
    for (const auto& [name, pick, pick_sim] : measures) {
        const std::string bench = ranking(names, [&](std::size_t i) { return pick(ctl[i]); });
        const std::string sim = ranking(names, [&](std::size_t i) { return pick_sim(study[i].metrics); });
        INFO(name << ": experiment " << bench << ", simulation study " << sim);
        CHECK(bench == sim);
    }
    // MODEL.md §7: SMC-NDOB the most comfortable, well below passive; RSD and RTF below 1.
    CHECK(*ctl[2].rms_acc_w.mean < 0.5 * *ctl[0].rms_acc_w.mean);
    CHECK(*ctl[2].rms_acc_w.change_vs_passive_pct < -50.0);
    for (const auto& c : ctl) {
        CHECK(*c.peak_rsd.mean < 1.0);
        CHECK(*c.peak_rtf.mean < 1.0);
        CHECK(c.repetitions == 1);
    }
}

TEST_CASE("experiment report: the report made live equals `suspd report` on the recording, and is saved next to it") {
    const config::DaemonConfig cfg = test::sim_config();
    const config::ExperimentSpec spec = config::load_experiment(test::source("tests/experiment/data/short-sine.yaml"));
    Files f("live.rec");
    const test::Run run = test::run(cfg, spec, f.rec);
    REQUIRE(run.result.report);
    daemon::ReportOptions opt;
    opt.traces = true;
    const daemon::RecordingReport from_file = daemon::analyse_recording(f.rec, opt);
    const std::string live = daemon::report_json({*run.result.report}).dump();
    const std::string file = daemon::report_json({from_file}).dump();
    REQUIRE(live == file);
    REQUIRE(daemon::report_text({*run.result.report}) == daemon::report_text({from_file}));
    REQUIRE(run.result.report->segments.size() == 2);
    // The figure's traces too (what the PNG is drawn from).
    for (std::size_t i = 0; i < 2; ++i) {
        const auto& a = run.result.report->segments[i].trace;
        const auto& b = from_file.segments[i].trace;
        REQUIRE(a.size() == b.size());
        REQUIRE(!a.empty());
        for (std::size_t k = 0; k < a.size(); ++k) REQUIRE(a[k].v == b[k].v);
    }

    const daemon::ReportFiles files = daemon::write_report_files(*run.result.report);
    REQUIRE(files.ok());
    REQUIRE(std::filesystem::exists(files.txt));
    REQUIRE(std::filesystem::exists(files.json));
    std::ifstream in(files.json);
    const nlohmann::json j = nlohmann::json::parse(in);
    REQUIRE(j.dump().find("short-sine") != std::string::npos);
}
