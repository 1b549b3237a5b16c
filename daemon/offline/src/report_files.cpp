// The report's three files next to the recording.
#include "suspd/offline/report_files.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>

namespace suspd::daemon {

namespace {

bool ends_with(const std::string& s, const char* tail) {
    const std::size_t n = std::strlen(tail);
    return s.size() > n && s.compare(s.size() - n, n, tail) == 0;
}

// False with `error` naming the file and the cause.
bool write_text(const std::string& path, const std::string& text, std::string& error) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    if (f) f << text;
    if (f) f.close();
    if (!f) {
        error = path + ": cannot write (" + std::strerror(errno) + ")";
        return false;
    }
    return true;
}

}  // namespace

std::string report_base_path(const std::string& recording_path) {
    std::string base = recording_path;
    for (const char* ext : {".suspd", ".rec"}) {
        if (ends_with(base, ext) && base[base.size() - std::strlen(ext) - 1] != '/') {
            base.erase(base.size() - std::strlen(ext));
            break;
        }
    }
    return base + ".report";
}

ReportFiles write_report_files(const RecordingReport& r, const std::string& python) {
    ReportFiles out;
    const std::string base = report_base_path(r.path);
    out.txt = base + ".txt";
    out.json = base + ".json";
    out.png = base + ".png";
    if (!r.recording) {
        out.error = r.path + ": not a recording (" + r.error + "): no report written";
        return out;
    }
    if (write_text(out.txt, report_text({r}), out.error)) out.written.push_back(out.txt);
    // replace: paths and header strings are not always UTF-8.
    const std::string json = report_json({r}).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
    std::string json_error;
    if (write_text(out.json, json, json_error)) out.written.push_back(out.json);
    if (out.error.empty()) out.error = json_error;
    const FigureResult fig = write_figure({r}, out.png, python);
    if (fig.ok) out.written.push_back(out.png);
    else out.png_error = fig.message;
    return out;
}

ReportFiles write_report_files(const std::string& recording_path, const ReportOptions& opt, const std::string& python) {
    ReportOptions o = opt;
    o.traces = true;
    return write_report_files(analyse_recording(recording_path, o), python);
}

}  // namespace suspd::daemon
