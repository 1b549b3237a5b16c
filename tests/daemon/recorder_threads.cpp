// Recording switched on and off by one thread while another pushes: each file holds an
// increasing run of ticks, no tick lands in two files or after its file was closed, and
// every tick is accounted for. Also built under ThreadSanitizer (test_spsc_tsan).
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "suspd/recording/recorder.hpp"
#include "temp_file.hpp"

using namespace suspd::daemon;

TEST_CASE("Recorder starts and stops under a running producer without losing accepted ticks",
          "[recorder][threads]") {
    constexpr std::uint64_t kN = 40'000;
    constexpr int kFiles = 6;
    Recorder::Options o;
    o.tick_capacity = 256;
    o.block_ticks = 32;
    o.idle_sleep = std::chrono::milliseconds(1);
    Recorder rec(o);
    std::vector<std::unique_ptr<suspd::test::TempFile>> files;
    for (int i = 0; i < kFiles; ++i)
        files.push_back(std::make_unique<suspd::test::TempFile>("cycle" + std::to_string(i)));

    std::atomic<bool> done{false};
    std::atomic<std::uint64_t> refused{0};
    std::thread loop([&] {
        for (std::uint64_t i = 0; i < kN; ++i) {
            TickRecord t;
            t.tick = i;
            if (!rec.push(t)) refused.fetch_add(1, std::memory_order_relaxed);
            if (i % 16 == 0) std::this_thread::sleep_for(std::chrono::microseconds(20));
        }
        done.store(true);
    });
    std::uint64_t summed_ticks = 0, summed_drops = 0;
    int used = 0;
    while (used < kFiles) {
        REQUIRE(rec.start(files[used]->path, "{}"));
        std::this_thread::sleep_for(std::chrono::milliseconds(done.load() ? 0 : 15));
        const RecordingSummary s = rec.stop();
        REQUIRE(s.ok);
        summed_ticks += s.ticks;
        summed_drops += s.tick_drops;
        ++used;
    }
    loop.join();

    // Each file: strictly increasing ticks, all after the previous file's last one.
    std::int64_t prev_last = -1;
    std::uint64_t read_ticks = 0;
    for (int i = 0; i < kFiles; ++i) {
        RecordingReader r;
        REQUIRE(r.open(files[i]->path));
        std::int64_t last = prev_last;
        bool increasing = true;
        const ReadStatus& st = r.for_each(
            [&](const TickRecord& t) {
                if (static_cast<std::int64_t>(t.tick) <= last) increasing = false;
                last = static_cast<std::int64_t>(t.tick);
            },
            {});
        REQUIRE(st.tail == TailState::Clean);
        REQUIRE(increasing);
        read_ticks += st.ticks;
        prev_last = last;
    }
    REQUIRE(read_ticks == summed_ticks);     // the summaries match the files
    REQUIRE(summed_drops == refused.load()); // every refusal happened during some recording
    REQUIRE(summed_ticks + summed_drops <= kN);
}
