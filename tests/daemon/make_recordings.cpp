// Writes recordings with the C++ writer, and what the C++ reader reads back from them, for
// the tests outside C++ (the Python reader) and for the fuzz seeds:
//
//   make_recordings DIR [--small]
//
// DIR/clean.rec, DIR/corrupt.rec (a block in the middle damaged), DIR/torn.rec (cut inside
// its last block), DIR/v2.rec (clean.rec as format version 2 wrote it: no road_cmd), each
// with DIR/NAME.expected.json: every tick's fields by member (floats as their bit
// patterns), the events, the gaps and the tail, as RecordingReader sees them.
// --small: a few ticks and a minimal header (seed-sized), the same four files.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "suspd/config/daemon_config.hpp"
#include "suspd/recording/record_fields.hpp"
#include "suspd/recording/recording.hpp"
#include "suspd/service/status_json.hpp"

using namespace suspd::daemon;

namespace {

template <class T, class F>
auto bits(F v) {
    T b;
    static_assert(sizeof b == sizeof v);
    std::memcpy(&b, &v, sizeof b);
    return b;
}

// Every field differs from tick to tick; the doubles include the awkward ones (NaN with a
// payload, -0, a subnormal, infinities), which must survive bit for bit.
TickRecord make_tick(std::uint64_t i) {
    TickRecord r;
    r.tick = i;
    r.t_ns = static_cast<std::int64_t>(1'000'000 * i) - 7;
    r.counter[0] = static_cast<std::uint32_t>(3 * i);
    r.counter[1] = static_cast<std::uint32_t>(0xFFFF0000u + i);
    for (std::uint32_t k = 0; k < 4; ++k) r.ai[k] = static_cast<std::uint32_t>(i * 4 + k);
    const double x = static_cast<double>(i);
    const double odd[] = {bits<double>(0x7FF8'0000'0000'1234ull), -0.0, std::numeric_limits<double>::denorm_min(),
                          std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    r.x_chassis = i % 50 < 5 ? odd[i % 50] : 1e-3 * x;
    r.x_wheel = -2e-3 * x;
    r.x_road = 0.1 * x;
    r.acc = 9.81 + x / 3;
    r.x1 = x / 7;
    r.x2 = -x / 11;
    r.x3 = std::sqrt(x);
    r.x4 = x * x;
    r.d1hat = 1.0 / (1.0 + x);
    r.d2hat = -1.0 / (3.0 + x);
    r.S = x - 0.25;
    r.u_cmd = 5.0 + 0.001 * x;
    r.u_out = 5.0 - 0.001 * x;
    r.latency_us = static_cast<float>(i % 100) + 0.1f;
    r.compute_us = 1.0f / static_cast<float>(i + 1);
    r.state = static_cast<LoopState>(i / 100 % 3);
    r.controller = static_cast<std::uint8_t>(i / 250 % 3);
    r.fault = r.state == LoopState::Fault ? static_cast<FaultCause>(1 + i / 300 % 10) : FaultCause::None;
    r.daq_status = static_cast<std::uint8_t>(i % 7 == 0 ? 1 : 0);
    r.overruns = static_cast<std::uint32_t>(i / 10);
    r.saturated = static_cast<std::uint8_t>(i % 2);
    r.missed = static_cast<std::uint32_t>(i % 13 == 0 ? i / 13 : 0);
    r.road_cmd = i % 50 == 7 ? -0.0 : 0.02 * std::sin(0.01 * x);
    return r;
}

// A tick by member, independent of the field table (so the table is checked, not assumed).
nlohmann::json tick_json(const TickRecord& r) {
    nlohmann::json j;
    j["tick"] = r.tick;
    j["t_ns"] = r.t_ns;
    j["counter0"] = r.counter[0];
    j["counter1"] = r.counter[1];
    for (int k = 0; k < 4; ++k) j["ai" + std::to_string(k)] = r.ai[k];
    const std::pair<const char*, double> d[] = {{"x_chassis", r.x_chassis}, {"x_wheel", r.x_wheel}, {"x_road", r.x_road},
                                                {"acc", r.acc},             {"x1", r.x1},           {"x2", r.x2},
                                                {"x3", r.x3},               {"x4", r.x4},           {"d1hat", r.d1hat},
                                                {"d2hat", r.d2hat},         {"S", r.S},             {"u_cmd", r.u_cmd},
                                                {"u_out", r.u_out},         {"road_cmd", r.road_cmd}};
    for (const auto& [name, v] : d) j[name] = bits<std::uint64_t>(v);
    j["latency_us"] = bits<std::uint32_t>(r.latency_us);
    j["compute_us"] = bits<std::uint32_t>(r.compute_us);
    j["state"] = static_cast<unsigned>(r.state);
    j["controller"] = r.controller;
    j["fault"] = static_cast<unsigned>(r.fault);
    j["daq_status"] = r.daq_status;
    j["overruns"] = r.overruns;
    j["saturated"] = r.saturated;
    j["missed"] = r.missed;
    return j;
}

bool write(const std::string& path, const std::string& header, std::size_t ticks, std::size_t block_ticks) {
    RecordingWriter w(block_ticks, 4);
    if (!w.open(path, header, RecordingWriter::OpenMode::Truncate)) {
        std::fprintf(stderr, "make_recordings: %s\n", w.error().c_str());
        return false;
    }
    // The file's name only: the seeds are committed, and must not name this machine's paths.
    const std::string name = std::filesystem::path(path).filename().string();
    bool ok = w.append(make_event(0, EventKind::RecordStart, "record start: " + name));
    for (std::uint64_t i = 0; i < ticks; ++i) {
        ok = w.append(make_tick(i)) && ok;
        if (i % 97 == 0) ok = w.append(make_event(i, EventKind::GainChange, "lambda=" + std::to_string(i) + " \"q\"")) && ok;
    }
    ok = w.append(make_event(ticks, EventKind::RecordStop, "record stop")) && ok;
    return w.close() && ok;
}

std::vector<char> slurp(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void spit(const std::string& path, const std::vector<char>& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::uint32_t get_u32(const std::vector<char>& b, std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, &b[at], 4);
    return v;
}
void put_u32(std::vector<char>& b, std::uint32_t v) {
    const auto at = b.size();
    b.resize(at + 4);
    std::memcpy(&b[at], &v, 4);
}
void put_crc(std::vector<char>& b, std::size_t from) {
    put_u32(b, crc32(&b[from], b.size() - from));
}

// A version-3 file as version 2 wrote it: header version 2 with the 168/136 sizes and the
// layout without road_cmd, each tick cut to its first 168 bytes, every CRC made anew. The
// file must be intact (written by write() above); false if it is not what that writes.
bool to_version2(const std::vector<char>& v3, const std::string& header, std::vector<char>& out) {
    nlohmann::json h = nlohmann::json::parse(header);
    if (h.contains("tick_record")) {
        auto& fields = h["tick_record"]["fields"];
        if (fields.empty() || fields.back()["name"] != "road_cmd") return false;
        fields.erase(fields.size() - 1);
        h["tick_record"]["size"] = kTickRecordBytesV2;
    }
    const std::string json = h.dump();
    out.assign(v3.begin(), v3.begin() + 8);
    put_u32(out, 2);
    put_u32(out, static_cast<std::uint32_t>(kTickRecordBytesV2));
    put_u32(out, static_cast<std::uint32_t>(sizeof(EventRecord)));
    put_u32(out, static_cast<std::uint32_t>(json.size()));
    out.insert(out.end(), json.begin(), json.end());
    put_crc(out, 8);
    std::size_t at = 8 + 16 + header.size() + 4;
    while (at < v3.size()) {
        if (at + 16 > v3.size()) return false;
        const std::uint32_t kind = get_u32(v3, at + 4), count = get_u32(v3, at + 8), len = get_u32(v3, at + 12);
        const bool ticks = (kind & 0xFFFF) == static_cast<std::uint32_t>(BlockKind::Ticks);
        const std::size_t rec = ticks ? sizeof(TickRecord) : sizeof(EventRecord);
        const std::size_t keep = ticks ? kTickRecordBytesV2 : sizeof(EventRecord);
        if (len != count * rec || at + 16 + len + 4 > v3.size()) return false;
        const std::size_t start = out.size();
        out.insert(out.end(), v3.begin() + static_cast<std::ptrdiff_t>(at), v3.begin() + static_cast<std::ptrdiff_t>(at + 12));
        put_u32(out, static_cast<std::uint32_t>(count * keep));
        for (std::size_t i = 0; i < count; ++i) {
            const auto r = v3.begin() + static_cast<std::ptrdiff_t>(at + 16 + i * rec);
            out.insert(out.end(), r, r + static_cast<std::ptrdiff_t>(keep));
        }
        put_crc(out, start + 4);
        at += 16 + len + 4;
    }
    return true;
}

// What the C++ reader makes of the file.
bool write_expected(const std::string& rec, const std::string& out) {
    RecordingReader r;
    if (!r.open(rec)) {
        std::fprintf(stderr, "make_recordings: %s\n", r.error().c_str());
        return false;
    }
    nlohmann::json ticks = nlohmann::json::array(), events = nlohmann::json::array(), gaps = nlohmann::json::array();
    const ReadStatus& s = r.for_each([&](const TickRecord& t) { ticks.push_back(tick_json(t)); },
                                     [&](const EventRecord& e) {
                                         events.push_back({{"tick", e.tick},
                                                           {"kind", static_cast<unsigned>(e.kind)},
                                                           {"text", std::string(event_text(e))}});
                                     });
    for (const Gap& g : s.gaps) gaps.push_back({{"offset", g.offset}, {"bytes", g.bytes}});
    const nlohmann::json j = {{"ticks", ticks},         {"events", events},
                              {"gaps", gaps},           {"tail", to_string(s.tail)},
                              {"tail_offset", s.tail_offset}, {"header_json", r.header_json()}};
    std::ofstream(out) << j.dump() << "\n";
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: make_recordings DIR [--small]\n");
        return 2;
    }
    const std::string dir = argv[1];
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    const bool small = argc > 2 && std::string(argv[2]) == "--small";
    // The daemon's own header (defaults: no file read), or for seeds only the record layout.
    const std::string header = small ? record_layout_json().dump()
                                     : recording_header(suspd::config::DaemonConfig{}, "sim").dump();
    const std::size_t n = small ? 6 : 1000, block = small ? 2 : 64;
    const std::string clean = dir + "/clean.rec", corrupt = dir + "/corrupt.rec", torn = dir + "/torn.rec",
                      v2 = dir + "/v2.rec";
    if (!write(clean, header, n, block)) return 1;
    std::vector<char> bytes = slurp(clean);
    // The middle tick block's payload gets one byte flipped: its CRC fails, the reader resyncs.
    const std::size_t header_end = 8 + 16 + header.size() + 4;
    std::size_t at = header_end, tick_blocks = 0, target = n / block / 2, flip = 0;
    while (at + 16 <= bytes.size()) {
        std::uint32_t kind = 0, len = 0;
        std::memcpy(&kind, &bytes[at + 4], 2);
        std::memcpy(&len, &bytes[at + 12], 4);
        if ((kind & 0xFFFF) == 1 && tick_blocks++ == target) flip = at + 16 + 40;
        at += 16 + len + 4;
    }
    if (flip == 0) return 1;
    bytes[flip] = static_cast<char>(bytes[flip] ^ 0x5A);
    spit(corrupt, bytes);
    bytes = slurp(clean);
    bytes.resize(bytes.size() - 30);  // inside the last block
    spit(torn, bytes);
    std::vector<char> old;
    if (!to_version2(slurp(clean), header, old)) {
        std::fprintf(stderr, "make_recordings: %s is not what this program writes\n", clean.c_str());
        return 1;
    }
    spit(v2, old);
    for (const std::string& f : {clean, corrupt, torn, v2})
        if (!write_expected(f, f.substr(0, f.size() - 4) + ".expected.json")) return 1;
    return 0;
}
