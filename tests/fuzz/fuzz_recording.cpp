// Fuzz target: any bytes as a recording file. The verifying reader and the summary behind
// `suspd recording info` (its JSON and text too) must take every file without crashing,
// throwing or reading past what they verified. A file rather than memory: the reader's
// input is a path, as for the command. Each input is read twice: as it is, and with its
// CRCs made right, so that mutations reach the header JSON and the records behind them.
#include <fcntl.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "suspd/recording/recording.hpp"
#include "suspd/recording/recording_info.hpp"
#include "suspd/recording/replay_input.hpp"

namespace {

const std::string& scratch() {
    static const std::string path = [] {
        char tmpl[] = "/tmp/fuzz_recording-XXXXXX";
        const int fd = ::mkstemp(tmpl);
        if (fd < 0) std::abort();
        ::close(fd);
        return std::string(tmpl);
    }();
    return path;
}

std::uint32_t get_u32(const std::uint8_t* p) {
    return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
           static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
void put_u32(std::uint8_t* p, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

// The header's CRC, then each block's the framing leads to (a bad magic: on byte by byte).
std::vector<std::uint8_t> with_crcs_fixed(const std::uint8_t* data, std::size_t size) {
    std::vector<std::uint8_t> b(data, data + size);
    if (size < 24) return b;
    const std::uint64_t json_len = get_u32(&b[20]);
    std::uint64_t at = 24 + json_len + 4;
    if (at > size) return b;
    put_u32(&b[24 + json_len], suspd::daemon::crc32(&b[8], 16 + json_len));
    while (at + 16 <= size) {
        const std::uint64_t end = at + 16 + get_u32(&b[at + 12]);
        if (get_u32(&b[at]) != suspd::daemon::kBlockMagic || end + 4 > size) {
            ++at;
            continue;
        }
        put_u32(&b[end], suspd::daemon::crc32(&b[at + 4], 12 + (end - at - 16)));
        at = end + 4;
    }
    return b;
}

void put(const std::uint8_t* data, std::size_t size) {
    const int fd = ::open(scratch().c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
    if (fd < 0) std::abort();
    for (std::size_t done = 0; done < size;) {
        const ssize_t w = ::write(fd, data + done, size - done);
        if (w <= 0) std::abort();
        done += static_cast<std::size_t>(w);
    }
    ::close(fd);
}

void read_all(std::size_t size) {
    try {
        using namespace suspd::daemon;
        RecordingReader r;
        if (r.open(scratch())) {
            // What replay reads of the header: a bad one is a runtime_error naming the key.
            try {
                const RecordedSetup setup = parse_recorded_setup(r.header_json());
                (void)replay_daq_config(setup);
            } catch (const std::runtime_error&) {
            }
            std::uint64_t ticks = 0, events = 0;
            TickRecord prev{};
            const ReadStatus& s = r.for_each(
                [&](const TickRecord& t) {
                    (void)replay_frame(t, ticks > 0 ? &prev : nullptr);
                    prev = t;
                    ++ticks;
                },
                [&](const EventRecord&) { ++events; });
            if (!s.finished || s.ticks != ticks || s.events != events || s.tail_offset > size) {
                std::fprintf(stderr, "FINDING: reader status inconsistent\n");
                std::abort();
            }
        }
        const RecordingInfo info = summarize_recording(scratch());
        (void)info_json(info).dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
        (void)info_text(info);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "FINDING: recording info threw %s\n", e.what());
        std::abort();
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    put(data, size);
    read_all(size);
    const std::vector<std::uint8_t> fixed = with_crcs_fixed(data, size);
    put(fixed.data(), fixed.size());
    read_all(size);
    return 0;
}
