// `suspd report --png`: the six-panel figure through the figure script.
//
// Why a Python script and not a C++ plotting library: the project already draws the
// paper's figure with matplotlib (sim/plot_traces.py), and report_figure.py is that same
// code, generalised to any set of traces (plot_traces.py now calls it), so a report and a
// `suspd sim --trace` figure look alike. Debian's C++ options would be a second plotting
// stack to learn and keep consistent (matplot++ is not in bookworm; PLplot/gnuplot-iostream
// need their own styling), and matplotlib is optional at run time: without it --png fails
// with its own message while the table and JSON still print. The daemon itself never links
// any of it.
//
// An experiment's figure overlays its controllers, one window each, time from each window's
// start (the paper's Figs. 10 and 11).
//
// The traces cross over as CSV files (t,acc,x1,rsd,rtf,zr,u: the columns of the sim trace)
// in a private temporary directory, with a manifest naming them; at most 2 points per
// decimation bucket each, so the files stay small whatever the recording's length.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "suspd/offline/report.hpp"

extern char** environ;

namespace suspd::daemon {

namespace fs = std::filesystem;

namespace {

constexpr const char* kScript = "report_figure.py";
// The script exits with this when matplotlib cannot be imported.
constexpr int kScriptNoMatplotlib = 3;

bool is_file(const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec);
}

std::string default_python() {
    if (const char* env = std::getenv("SUSPD_PYTHON"); env != nullptr && *env != '\0') return env;
    // Debian's interpreter, the one python3-matplotlib installs for (a virtualenv or pyenv
    // python3 earlier on PATH usually has no matplotlib); else whatever PATH has.
    if (::access("/usr/bin/python3", X_OK) == 0) return "/usr/bin/python3";
    return "python3";
}

struct TempDir {
    std::string path;
    TempDir() {
        std::string t = (fs::temp_directory_path() / "suspd-report-XXXXXX").string();
        if (::mkdtemp(t.data()) != nullptr) path = t;
    }
    ~TempDir() {
        std::error_code ec;
        if (!path.empty()) fs::remove_all(path, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
};

bool write_trace_csv(const fs::path& p, const Segment& g) {
    std::FILE* f = std::fopen(p.c_str(), "w");
    if (f == nullptr) return false;
    std::fputs("t,acc,x1,rsd,rtf,zr,u\n", f);
    for (const TraceDecimator::Point& pt : g.trace) {
        std::fprintf(f, "%.6f", pt.t);
        for (const double v : pt.v) std::fprintf(f, ",%.6e", v);  // NaN prints as nan: the script reads it
        std::fputc('\n', f);
    }
    return std::fclose(f) == 0;
}

// The segments the figure shows of a report: every one with a trace; of an experiment, one
// window per controller (its first completed one, else its first), overlaid.
std::vector<std::size_t> drawn_segments(const RecordingReport& r) {
    std::vector<std::size_t> out;
    if (!r.experiment) {
        for (std::size_t k = 0; k < r.segments.size(); ++k)
            if (!r.segments[k].trace.empty()) out.push_back(k);
        return out;
    }
    for (const ControllerSummary& c : r.experiment->controllers) {
        std::optional<std::size_t> first, completed;
        for (std::size_t k = 0; k < r.segments.size(); ++k) {
            const Segment& g = r.segments[k];
            if (g.controller != c.controller || g.trace.empty()) continue;
            if (!first) first = k;
            if (!completed && g.window && g.window->completed) completed = k;
        }
        if (completed || first) out.push_back(completed ? *completed : *first);
    }
    return out;
}

}  // namespace

std::string figure_script_path() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const fs::path installed = exe.parent_path().parent_path() / "share" / "suspd" / kScript;
        if (is_file(installed)) return installed.string();
    }
    // The source tree this binary was built from (this file is daemon/offline/src/).
    const fs::path src = fs::path(__FILE__).parent_path().parent_path().parent_path().parent_path() / "sim" / kScript;
    if (src.is_absolute()) return is_file(src) ? src.string() : std::string();
    // A compiler cache may have made __FILE__ relative to the build directory this was
    // compiled in (ccache's base_dir): one of the binary's parent directories, in a build tree.
    if (!ec) {
        fs::path dir = exe.parent_path();
        for (int up = 0; up < 4 && !dir.empty(); ++up, dir = dir.parent_path()) {
            const fs::path p = (dir / src).lexically_normal();
            if (is_file(p)) return p.string();
            if (dir == dir.root_path()) break;
        }
    }
    return {};
}

FigureResult write_figure(const std::vector<RecordingReport>& rs, const std::string& png, const std::string& python) {
    FigureResult res;
    const std::string script = figure_script_path();
    if (script.empty()) {
        res.message = std::string("the figure script ") + kScript + " is not installed (share/suspd beside the binary)";
        return res;
    }
    TempDir dir;
    if (dir.path.empty()) {
        res.message = std::string("cannot create a temporary directory: ") + std::strerror(errno);
        return res;
    }
    nlohmann::ordered_json man;
    man["title"] = "suspd report";
    man["time_from"] = "each segment's start";
    nlohmann::ordered_json traces = nlohmann::ordered_json::array();
    const bool one = rs.size() == 1;
    for (std::size_t i = 0; i < rs.size(); ++i) {
        for (const std::size_t k : drawn_segments(rs[i])) {
            const Segment& g = rs[i].segments[k];
            const std::string name = "seg-" + std::to_string(i + 1) + "-" + std::to_string(k + 1) + ".csv";
            if (!write_trace_csv(fs::path(dir.path) / name, g)) {
                res.message = "cannot write a trace into the temporary directory";
                return res;
            }
            char label[256];
            if (g.window)
                std::snprintf(label, sizeof label, "%s%s (segment %d, repetition %d%s)",
                              one ? "" : (std::to_string(i + 1) + ": ").c_str(), g.controller.c_str(), g.window->n,
                              g.window->rep, g.window->completed ? "" : ", cut short");
            else
                std::snprintf(label, sizeof label, "%zu.%zu %s (%.1f-%.1f s)", i + 1, k + 1, g.controller.c_str(),
                              g.t0, g.t1);
            traces.push_back({{"label", label}, {"controller", g.controller}, {"recording", i + 1}, {"csv", name}});
        }
        if (const auto& e = rs[i].experiment) {
            man["time_from"] = "each window's start";
            man["colour_by"] = "controller";  // one trace each: the paper's figures' styles
            if (one)
                man["title"] = "experiment " + (e->name.empty() ? std::string("(unnamed)") : e->name) + ", road " + e->road;
        }
    }
    if (traces.empty()) man["title"] = "suspd report: no armed segment";  // empty panels, still a figure
    man["traces"] = std::move(traces);
    const fs::path manifest = fs::path(dir.path) / "manifest.json";
    {
        std::ofstream m(manifest);
        m << man.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        if (!m) {
            res.message = "cannot write the figure's manifest";
            return res;
        }
    }

    const std::string py = python.empty() ? default_python() : python;
    std::string a0 = py, a1 = script, a2 = manifest.string(), a3 = "-o", a4 = png;
    char* argv[] = {a0.data(), a1.data(), a2.data(), a3.data(), a4.data(), nullptr};
    // The script's stdout goes to our stderr: stdout is the table or the JSON.
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, STDERR_FILENO, STDOUT_FILENO);
    pid_t pid = -1;
    const int rc = py.find('/') != std::string::npos ? ::posix_spawn(&pid, py.c_str(), &fa, nullptr, argv, environ)
                                                     : ::posix_spawnp(&pid, py.c_str(), &fa, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) {
        res.message = "cannot run " + py + " (" + std::strerror(rc) + "): --png needs python3 with matplotlib";
        return res;
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) {
            res.message = std::string("waiting for the figure script: ") + std::strerror(errno);
            return res;
        }
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
        if (!is_file(png)) {
            res.message = "the figure script wrote no " + png;
            return res;
        }
        res.ok = true;
        return res;
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) == kScriptNoMatplotlib)
        res.message = py + " has no matplotlib (Debian: apt install python3-matplotlib)";
    else if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
        res.message = "cannot run " + py + ": --png needs python3 with matplotlib";
    else if (WIFEXITED(status))
        res.message = "the figure script failed (exit " + std::to_string(WEXITSTATUS(status)) + ")";
    else
        res.message = "the figure script was killed by signal " + std::to_string(WTERMSIG(status));
    return res;
}

}  // namespace suspd::daemon
