// recording_check FILE — is FILE a complete recording? For the system test, in the guest,
// after `systemctl stop`: prints one JSON line (ticks, events, first/last tick, tick-number
// jumps, gaps, tail, whether it opens with record_start and ends with record_stop) and exits
// 0 only if the file verifies end to end: a clean tail, no gap, at least one tick, every tick
// from the first to the last (numbers rising by 1), and both the start and the stop event.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>

#include "suspd/recording/recording.hpp"

int main(int argc, char** argv) {
    using namespace suspd::daemon;
    if (argc != 2) {
        std::fprintf(stderr, "usage: recording_check FILE\n");
        return 2;
    }
    RecordingReader reader;
    if (!reader.open(argv[1])) {
        std::printf("%s\n", nlohmann::json{{"file", argv[1]}, {"error", reader.error()}}.dump().c_str());
        return 1;
    }
    std::uint64_t ticks = 0, first = 0, last = 0, jumps = 0;
    bool has_start = false, has_stop = false;
    std::string last_event;
    const ReadStatus& st = reader.for_each(
        [&](const TickRecord& t) {
            if (ticks == 0) first = t.tick;
            else if (t.tick != last + 1) ++jumps;  // a tick is one loop pass: missed slots are not ticks
            last = t.tick;
            ++ticks;
        },
        [&](const EventRecord& e) {
            has_start = has_start || e.kind == EventKind::RecordStart;
            has_stop = has_stop || e.kind == EventKind::RecordStop;
            last_event = to_string(e.kind);
        });
    const bool complete = st.tail == TailState::Clean && st.gaps.empty() && ticks > 0 && jumps == 0 &&
                          has_start && has_stop && last_event == "record_stop";
    nlohmann::ordered_json j;
    j["file"] = argv[1];
    j["ticks"] = ticks;
    j["events"] = st.events;
    j["first_tick"] = first;
    j["last_tick"] = last;
    j["jumps"] = jumps;
    j["gaps"] = st.gaps.size();
    j["tail"] = to_string(st.tail);
    j["record_start"] = has_start;
    j["record_stop"] = has_stop;
    j["last_event"] = last_event;
    j["complete"] = complete;
    std::printf("%s\n", j.dump().c_str());
    return complete ? 0 : 1;
}
