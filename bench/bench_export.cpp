// `suspd export` on an hour at 1 kHz: writes such a recording (3.6 M ticks, a few events)
// with the daemon's writer, then times the CSV and the MAT export of it (the library calls
// the command makes, into files beside it), and the MAT export compressed.
//
//   suspd_bench_export [DIR] [--ticks N] [--keep] [--no-zlib]
//
// DIR defaults to the system's temporary directory; the files are removed unless --keep;
// --no-zlib skips the compressed MAT export (the slow one).
// Prints one line per step: seconds, output size, throughput. Not a CTest test.
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "suspd/recording/mat_export.hpp"
#include "suspd/recording/recording.hpp"

using namespace suspd::daemon;

namespace {

TickRecord tick_at(std::uint64_t i) {
    // Plausible signals: smooth positions, noisy codes, mostly-constant enums.
    const double t = static_cast<double>(i) * 1e-3;
    TickRecord r;
    r.tick = i;
    r.t_ns = 123'456'789'000 + static_cast<std::int64_t>(i) * 1'000'000 + static_cast<std::int64_t>(i * 7919 % 50'000);
    r.counter[0] = static_cast<std::uint32_t>(10'000 + 800 * std::sin(t));
    r.counter[1] = static_cast<std::uint32_t>(20'000 + 300 * std::sin(3 * t));
    for (std::uint32_t k = 0; k < 4; ++k) r.ai[k] = static_cast<std::uint32_t>((i * 2654435761u + k * 40503u) % 16'777'216u);
    r.x_chassis = 0.02 * std::sin(2.1 * t);
    r.x_wheel = 0.01 * std::sin(11.3 * t);
    r.x_road = 0.05 * std::sin(0.7 * t);
    r.acc = -0.02 * 2.1 * 2.1 * std::sin(2.1 * t) + 1e-4 * static_cast<double>(i % 17);
    r.x1 = r.x_chassis + 1e-5;
    r.x2 = 0.042 * std::cos(2.1 * t);
    r.x3 = r.x_wheel;
    r.x4 = 0.113 * std::cos(11.3 * t);
    r.d1hat = 1e-3 * std::sin(t);
    r.d2hat = 1e-2 * std::cos(t);
    r.S = r.x2 + 10 * r.x1;
    r.u_cmd = 5 + 2 * std::sin(t);
    r.u_out = r.u_cmd;
    r.latency_us = 3.0f + static_cast<float>(i % 23) * 0.37f;
    r.compute_us = 12.0f + static_cast<float>(i % 11) * 0.91f;
    r.state = i < 1000 ? LoopState::Idle : LoopState::Armed;
    r.controller = 2;
    return r;
}

// This process's CPU time (user + system), seconds: on a shared machine the wall-clock
// time includes waiting for a core.
double cpu_seconds() {
    rusage u{};
    ::getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

double seconds(std::chrono::steady_clock::time_point a) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

long peak_rss_mb() {
    rusage u{};
    ::getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss / 1024;
}

double mb(const std::string& path) {
    std::error_code ec;
    return static_cast<double>(std::filesystem::file_size(path, ec)) / 1e6;
}

}  // namespace

int main(int argc, char** argv) {
    std::string dir = std::filesystem::temp_directory_path().string();
    std::uint64_t n = 3'600'000;
    bool keep = false, zlib = true;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--ticks" && i + 1 < argc) n = std::strtoull(argv[++i], nullptr, 10);
        else if (a == "--keep") keep = true;
        else if (a == "--no-zlib") zlib = false;
        else dir = a;
    }
    const std::string rec = dir + "/bench-export.rec", csv = dir + "/bench-export.csv", mat = dir + "/bench-export.mat",
                      matz = dir + "/bench-export-z.mat";

    auto t0 = std::chrono::steady_clock::now();
    {
        RecordingWriter w(256, 32);
        if (!w.open(rec, R"({"format": "suspd-recording", "rate_hz": 1000.0, "backend": "sim"})",
                    RecordingWriter::OpenMode::Truncate)) {
            std::fprintf(stderr, "bench_export: %s\n", w.error().c_str());
            return 1;
        }
        w.append(make_event(0, EventKind::RecordStart, "record start"));
        for (std::uint64_t i = 0; i < n; ++i) {
            w.append(tick_at(i));
            if (i % 60'000 == 0) w.append(make_event(i, EventKind::GainChange, "lambda=" + std::to_string(i / 60'000)));
        }
        w.append(make_event(n, EventKind::RecordStop, "record stop"));
        if (!w.close(false)) {
            std::fprintf(stderr, "bench_export: %s\n", w.error().c_str());
            return 1;
        }
    }
    std::printf("recording  %8.2f s  %8.1f MB  %llu ticks\n", seconds(t0), mb(rec), static_cast<unsigned long long>(n));

    int rc = 0;
    {
        RecordingReader r;
        if (!r.open(rec)) return 1;
        t0 = std::chrono::steady_clock::now();
        const double c0 = cpu_seconds();
        std::uint64_t scanned = 0;
        r.for_each([&](const TickRecord&) { ++scanned; }, {});
        const double s = seconds(t0);
        std::printf("read only  %8.2f s  %8s     %6.0f MB/s  cpu %5.2f s  (the reader's share of both exports)\n", s, "",
                    mb(rec) / s, cpu_seconds() - c0);
    }
    {
        RecordingReader r;
        if (!r.open(rec)) return 1;
        t0 = std::chrono::steady_clock::now();
        const double c0 = cpu_seconds();
        std::ofstream out(csv, std::ios::binary | std::ios::trunc);
        std::ofstream ev(csv + ".events", std::ios::binary | std::ios::trunc);
        const std::uint64_t rows = export_csv(r, out, &ev);
        out.close();
        const double s = seconds(t0);
        std::printf("--csv      %8.2f s  %8.1f MB  %6.0f MB/s  cpu %5.2f s  %llu rows%s\n", s, mb(csv), mb(csv) / s,
                    cpu_seconds() - c0, static_cast<unsigned long long>(rows), out ? "" : "  WRITE FAILED");
        rc |= out ? 0 : 1;
    }
    for (const bool z : {false, true}) {
        if (z && !zlib) continue;
        RecordingReader r;
        if (!r.open(rec)) return 1;
        t0 = std::chrono::steady_clock::now();
        const double c0 = cpu_seconds();
        MatExportResult res;
        MatExportOptions opt;
        opt.compress = z;
        opt.reserve_ticks = static_cast<std::uint64_t>(std::filesystem::file_size(rec)) / sizeof(TickRecord);
        const bool ok = export_mat(r, z ? matz : mat, res, opt);
        const double s = seconds(t0);
        std::printf("--mat%s  %8.2f s  %8.1f MB  %6.0f MB/s  cpu %5.2f s  peak RSS %ld MB%s%s\n", z ? " (z)" : "    ", s,
                    mb(z ? matz : mat), mb(z ? matz : mat) / s, cpu_seconds() - c0, peak_rss_mb(), ok ? "" : "  FAILED: ",
                    res.error.c_str());
        rc |= ok ? 0 : 1;
    }
    {
        // What fresh memory costs here: the MAT export touches mat_bytes_per_tick() a tick.
        const std::size_t bytes = static_cast<std::size_t>(n) * mat_bytes_per_tick();
        t0 = std::chrono::steady_clock::now();
        std::vector<unsigned char> touch(bytes);
        std::printf("memory     %8.2f s  %8.1f MB  (allocating and zeroing the MAT export's columns, for scale)\n",
                    seconds(t0), static_cast<double>(touch.size()) / 1e6);
    }
    if (!keep)
        for (const std::string& f : {rec, csv, csv + ".events", mat, matz}) std::filesystem::remove(f);
    return rc;
}
