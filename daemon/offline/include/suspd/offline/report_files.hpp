// The report saved next to its recording: `<recording>.report.txt`, `.report.json` and
// `.report.png` (the recording's name without its .suspd/.rec extension), as an experiment
// leaves them at its end and `suspd report --save` writes them.
#pragma once
#include <string>
#include <vector>

#include "suspd/offline/report.hpp"

namespace suspd::daemon {

struct ReportFiles {
    std::string txt, json, png;        // where they go
    std::vector<std::string> written;  // what was written, in that order
    std::string error;                 // why the text or the JSON is not written (empty: both are)
    std::string png_error;             // why the figure is not (no matplotlib, ...): not an error
    bool ok() const noexcept { return error.empty(); }
};

// "runs/a.rec" -> "runs/a.report" (and .suspd likewise; any other name is kept whole).
std::string report_base_path(const std::string& recording_path);

// Writes the report of `r` (made with traces for the figure) next to r.path. `python` as
// for write_figure. \note Not real-time: files and a child process.
ReportFiles write_report_files(const RecordingReport& r, const std::string& python = {});
// Analyses the recording (with traces, whatever opt says), then as above. A file that is
// no recording gets nothing written, and error says why.
ReportFiles write_report_files(const std::string& recording_path, const ReportOptions& opt = {},
                               const std::string& python = {});

}  // namespace suspd::daemon
