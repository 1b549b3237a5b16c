// suspd: parse the command line and hand over to the subcommand.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "experiment_command.hpp"
#include "identify_command.hpp"
#include "tune_command.hpp"

int main(int argc, char** argv) {
    using namespace suspd::daemon;
    CLI::App app{"suspd: active-suspension controller for the pneumatic quarter-car bench"};
    app.require_subcommand(1);
    SimArgs sim;
    RunArgs run;
    SafeOutputArgs safe;
    RecordingArgs rec;
    ReplayArgs replay;
    ReportArgs report;
    ExportArgs exp;
    WebArgs web;
    add_sim_command(app, sim);
    add_run_command(app, run);
    add_safe_output_command(app, safe);
    add_recording_command(app, rec);
    add_replay_command(app, replay);
    add_report_command(app, report);
    add_export_command(app, exp);
    add_web_command(app, web);
    IdentifyArgs& identify = add_identify_command(app);
    TuneArgs& tune = add_tune_command(app);
    ExperimentArgs& experiment = add_experiment_command(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : kExitBadInput;
    }
    // What escapes a subcommand still ends the process in order (destructors run, so a
    // running loop stops on a safe tick), with a message rather than std::terminate.
    try {
        if (app.got_subcommand("sim")) return run_sim_command(sim);
        if (app.got_subcommand("run")) return run_run_command(run);
        if (app.got_subcommand("safe-output")) return run_safe_output_command(safe);
        if (app.got_subcommand("recording")) return run_recording_command(app, rec);
        if (app.got_subcommand("replay")) return run_replay_command(replay);
        if (app.got_subcommand("report")) return run_report_command(report);
        if (app.got_subcommand("export")) return run_export_command(exp);
        if (app.got_subcommand("identify")) return run_identify_command(identify);
        if (app.got_subcommand("tune")) return run_tune_command(tune);
        if (app.got_subcommand("experiment")) return run_experiment_command(experiment);
        if (app.got_subcommand("web")) return run_web_command(web);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "suspd: %s\n", e.what());
        return kExitRunFailed;
    } catch (...) {
        std::fprintf(stderr, "suspd: unknown exception\n");
        return kExitRunFailed;
    }
    return kExitBadInput;
}
