// Replay speed: a one-hour recording at 1 kHz (3.6 M ticks) of the simulated bench, made
// once, then replayed flat out and summarised (`recording info`).
//
//   suspd_bench_replay FILE [HOURS]   (FILE is made if missing; HOURS default 1)
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "suspd/config/daemon_config.hpp"
#include "suspd/offline/replay.hpp"
#include "suspd/realtime/pipeline.hpp"
#include "suspd/recording/recording_info.hpp"
#include "suspd/service/backend.hpp"
#include "suspd/service/status_json.hpp"

using namespace suspd;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void make_recording(const std::string& path, std::uint64_t ticks) {
    const config::DaemonConfig cfg =
        config::load_daemon_config(std::string(SUSPD_SOURCE_DIR) + "/config/sim.yaml", {{"sim.scenario", "iso-b"}});
    auto daq = daemon::make_daq(cfg, "sim");
    daq->open(cfg.channels);
    daemon::Pipeline pipe(*daq, cfg.channels, daemon::pipeline_spec(cfg));
    daemon::RecordingWriter w(static_cast<std::size_t>(cfg.recording.block_ticks));
    if (!w.open(path, daemon::recording_header(cfg, "sim", &daq->ai_slots()).dump()))
        throw std::runtime_error(w.error());
    bool armed = false;
    for (std::uint64_t k = 0; k < ticks; ++k) {
        const daemon::TickRecord& r = pipe.tick().run(k, static_cast<std::int64_t>(k) * 1'000'000, 0);
        if (!armed && pipe.tick().zeroed()) armed = pipe.tick().arm(nullptr);
        w.append(r);
    }
    if (!w.close()) throw std::runtime_error(w.error());
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s FILE [HOURS]\n", argv[0]);
        return 2;
    }
    const std::string path = argv[1];
    const double hours = argc > 2 ? std::stod(argv[2]) : 1.0;
    const auto ticks = static_cast<std::uint64_t>(hours * 3600.0 * 1000.0);
    if (!std::filesystem::exists(path)) {
        const auto t0 = std::chrono::steady_clock::now();
        make_recording(path, ticks);
        std::printf("made %s: %llu ticks in %.2f s\n", path.c_str(), static_cast<unsigned long long>(ticks), seconds_since(t0));
    }
    std::printf("file: %.1f MB\n", static_cast<double>(std::filesystem::file_size(path)) / 1e6);
    for (int rep = 0; rep < 3; ++rep) {
        auto t0 = std::chrono::steady_clock::now();
        const daemon::RecordingInfo info = daemon::summarize_recording(path);
        const double t_info = seconds_since(t0);
        t0 = std::chrono::steady_clock::now();
        const daemon::ReplayResult r = daemon::replay_recording(path, {});
        const double t_replay = seconds_since(t0);
        std::printf("recording info: %llu ticks in %.3f s; replay: %llu ticks in %.3f s (%.0f ns/tick), identical %s\n",
                    static_cast<unsigned long long>(info.ticks), t_info, static_cast<unsigned long long>(r.ticks),
                    t_replay, 1e9 * t_replay / static_cast<double>(r.ticks), r.identical ? "yes" : "no");
    }
    return 0;
}
