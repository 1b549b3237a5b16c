// `suspd report REC... [--png FILE] [--json] [--weighting W] [--save]`: the paper's metrics
// per armed segment of each recording, from the measured signals; per window and per
// controller for an experiment's recording; the six-panel figure; the files next to the
// recording. Any file may be given: none ends the process.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "suspd/control/metrics.hpp"
#include "suspd/offline/report.hpp"
#include "suspd/offline/report_files.hpp"

namespace suspd::daemon {

void add_report_command(CLI::App& app, ReportArgs& a) {
    CLI::App* s = app.add_subcommand(
        "report",
        "Metrics of each armed segment (ARMED under one controller, up to a disarm, fault, controller change "
        "or tick gap) of recordings, from the measured signals: rms_acc, rms_acc_w, crest_factor, mtvv, vdv, "
        "peak_acc, peak_x1, peak_rsd, peak_rtf (- or null where the recording has no channel for it). A "
        "recording of an experiment is reported per measured window, with the table of the paper's Tables 4/5 "
        "per controller. Exit status: 0 all read, 1 a recording is damaged (reported as far as it reads), 2 no "
        "file is a recording, the figure could not be drawn (--png) or a report file not written (--save)");
    s->add_option("files", a.files, "Recordings (side by side)")->required();
    s->add_option("--png", a.png, "Also draw the paper's six-panel figure of the segments into FILE "
                                  "(needs python3 with matplotlib)");
    s->add_flag("--json", a.json, "Print one JSON object instead of the table");
    s->add_option("--weighting", a.weighting,
                  "Frequency weighting of rms_acc_w, crest_factor, mtvv, vdv (default: the recording config's "
                  "metrics.weighting, else iso2631-wk)")
        ->check(CLI::IsMember({"iso2631-wk", "iso2631-wd", "paper-eq46"}));
    s->add_flag("--save", a.save,
                "Also write REC's report next to it: REC.report.txt, .report.json and .report.png (REC without "
                "its .suspd/.rec extension; without matplotlib the PNG is skipped, said so)");
}

int run_report_command(const ReportArgs& a) {
    const bool save = a.save;
    ReportOptions opt;
    opt.weighting = a.weighting;
    opt.traces = !a.png.empty() || save;
    std::vector<RecordingReport> rs;
    rs.reserve(a.files.size());
    bool any = false, damaged = false;
    for (const std::string& f : a.files) {
        rs.push_back(analyse_recording(f, opt));
        const RecordingReport& r = rs.back();
        if (!r.recording) {
            std::fprintf(stderr, "suspd report: %s: not a recording: %s\n", f.c_str(), r.error.c_str());
            continue;
        }
        any = true;
        damaged = damaged || r.damaged;
        for (const std::string& w : r.warnings)
            std::fprintf(stderr, "suspd report: %s: warning: %s\n", f.c_str(), w.c_str());
        if (r.segments.empty())
            std::fprintf(stderr, "suspd report: %s: %s\n", f.c_str(),
                         r.experiment ? "no measured window" : "no armed segment");
    }
    if (a.json) {
        // replace: paths and header strings are not always UTF-8.
        std::cout << report_json(rs).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    } else {
        std::cout << report_text(rs);
    }
    std::cout.flush();
    if (!any) return kExitBadInput;
    int rc = damaged ? kExitRecordingDamaged : kExitOk;
    if (!a.png.empty()) {
        const FigureResult fig = write_figure(rs, a.png);
        if (!fig.ok) {
            std::fprintf(stderr, "suspd report: --png %s: %s\n", a.png.c_str(), fig.message.c_str());
            rc = kExitBadInput;
        }
    }
    if (save) {
        for (const RecordingReport& r : rs) {
            if (!r.recording) continue;
            const ReportFiles files = write_report_files(r);
            for (const std::string& w : files.written) std::fprintf(stderr, "suspd report: wrote %s\n", w.c_str());
            if (!files.png_error.empty())
                std::fprintf(stderr, "suspd report: --save: no %s: %s\n", files.png.c_str(), files.png_error.c_str());
            if (!files.ok()) {
                std::fprintf(stderr, "suspd report: --save: %s\n", files.error.c_str());
                rc = kExitBadInput;
            }
        }
    }
    return rc;
}

}  // namespace suspd::daemon
