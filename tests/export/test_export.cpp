// `suspd export`: the CSV written by export_csv read back value by value against the
// reader, the events' times, the MAT writer's strings and failures, and the command's exit
// statuses and output files (export_command.cpp is compiled in, so they are checked here).
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "suspd/recording/mat_export.hpp"
#include "suspd/recording/record_fields.hpp"
#include "suspd/recording/recording.hpp"
#include "temp_file.hpp"

using namespace suspd::daemon;
using suspd::test::TempFile;

namespace {

template <class T, class F>
T bits(F v) {
    T b;
    static_assert(sizeof b == sizeof v);
    std::memcpy(&b, &v, sizeof b);
    return b;
}

// Ticks whose every field moves, with the doubles and floats that are hard to print:
// -0, a subnormal, infinities, NaN, the extremes of every integer type.
TickRecord make_tick(std::uint64_t i) {
    TickRecord r;
    r.tick = i == 3 ? std::numeric_limits<std::uint64_t>::max() : 100 + i;
    r.t_ns = 5'000'000'000 + static_cast<std::int64_t>(i) * 1'000'000 + (i == 2 ? 1 : 0);
    r.counter[0] = static_cast<std::uint32_t>(i * 7);
    r.counter[1] = std::numeric_limits<std::uint32_t>::max() - static_cast<std::uint32_t>(i);
    for (std::uint32_t k = 0; k < 4; ++k) r.ai[k] = static_cast<std::uint32_t>(i * 1000 + k);
    const double odd[] = {-0.0, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::infinity(),
                          -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN(),
                          std::numeric_limits<double>::max(), 0.1, 1.0 / 3.0};
    const double x = static_cast<double>(i);
    r.x_chassis = odd[i % 8];
    r.x_wheel = -x * 1e-3;
    r.x_road = x * 0.1;
    r.acc = 9.81 + x / 7;
    r.x1 = std::sqrt(x + 2);
    r.x2 = -1e300 * x;
    r.x3 = 1e-300 / (x + 1);
    r.x4 = x * x;
    r.d1hat = 1.0 / (x + 3);
    r.d2hat = -x / 11;
    r.S = x - 0.25;
    r.u_cmd = 5 + x / 1000;
    r.u_out = 5 - x / 1000;
    r.latency_us = i % 5 == 0 ? std::numeric_limits<float>::denorm_min() : 0.1f * static_cast<float>(i);
    r.compute_us = i % 6 == 0 ? -std::numeric_limits<float>::infinity() : 1.0f / static_cast<float>(i + 1);
    r.state = static_cast<LoopState>(i % 3);
    r.controller = static_cast<std::uint8_t>(i % 3);
    r.fault = static_cast<FaultCause>(i % 11);
    r.daq_status = static_cast<std::uint8_t>(i % 5);
    r.overruns = static_cast<std::uint32_t>(i / 3);
    r.saturated = static_cast<std::uint8_t>(i % 2);
    r.missed = i == 4 ? std::numeric_limits<std::uint32_t>::max() : 0;
    r.road_cmd = i % 9 == 0 ? odd[(i / 9) % 8] : -0.02 + x * 1e-5;
    return r;
}

void write_recording(const std::string& path, std::size_t n, const std::string& header = R"({"rate_hz": 1000.0})") {
    RecordingWriter w(16, 4);
    REQUIRE(w.open(path, header, RecordingWriter::OpenMode::Truncate));
    REQUIRE(w.append(make_event(100, EventKind::RecordStart, "start, \"quoted\"\nand a second line")));
    for (std::uint64_t i = 0; i < n; ++i) REQUIRE(w.append(make_tick(i)));
    REQUIRE(w.append(make_event(100 + n, EventKind::RecordStop, "stop")));
    REQUIRE(w.close());
}

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> f;
    std::size_t at = 0;
    for (;;) {
        const std::size_t c = line.find(',', at);
        f.push_back(line.substr(at, c == std::string::npos ? std::string::npos : c - at));
        if (c == std::string::npos) return f;
        at = c + 1;
    }
}

template <class T>
T parse(const std::string& s) {
    T v{};
    const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    REQUIRE(res.ec == std::errc{});
    REQUIRE(res.ptr == s.data() + s.size());
    return v;
}

// Equal bit for bit, or both NaN (the CSV's `nan` has no payload).
template <class F, class U>
bool same_float(F a, F b) {
    return (std::isnan(a) && std::isnan(b)) || bits<U>(a) == bits<U>(b);
}

// The field's value in the record, and the CSV cell parsed as that field's type.
bool cell_matches(const RecordField& f, const TickRecord& r, const std::string& cell) {
    const unsigned char* p = reinterpret_cast<const unsigned char*>(&r) + f.offset;
    auto load = [p](auto v) {
        std::memcpy(&v, p, sizeof v);
        return v;
    };
    if (f.type == "uint8") return parse<unsigned>(cell) == load(std::uint8_t{});
    if (f.type == "uint32") return parse<std::uint32_t>(cell) == load(std::uint32_t{});
    if (f.type == "uint64") return parse<std::uint64_t>(cell) == load(std::uint64_t{});
    if (f.type == "int64") return parse<std::int64_t>(cell) == load(std::int64_t{});
    if (f.type == "float32") return same_float<float, std::uint32_t>(parse<float>(cell), load(float{}));
    if (f.type == "float64") return same_float<double, std::uint64_t>(parse<double>(cell), load(double{}));
    FAIL("a field type the test does not know: " << f.type);
    return false;
}

std::string slurp(const std::string& path) {
    const auto b = suspd::test::read_bytes(path);
    return std::string(b.begin(), b.end());
}

// Files in the directory whose name starts with `stem` (left-over temporary files).
std::vector<std::string> files_like(const std::string& dir, const std::string& stem) {
    std::vector<std::string> v;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.path().filename().string().rfind(stem, 0) == 0) v.push_back(e.path().string());
    return v;
}

int run_export(const std::string& rec, const std::string& csv, const std::string& mat = "", const std::string& events = "") {
    ExportArgs a;
    a.file = rec;
    a.csv = csv;
    a.mat = mat;
    a.events = events;
    return run_export_command(a);
}

}  // namespace

TEST_CASE("export: every CSV value of every tick reads back as the reader's, under columns with units",
          "[export][csv]") {
    TempFile f("export-csv");
    const std::size_t n = 300;
    write_recording(f.path, n);
    std::vector<TickRecord> want;
    {
        RecordingReader r;
        REQUIRE(r.open(f.path));
        r.for_each([&](const TickRecord& t) { want.push_back(t); }, {});
    }
    REQUIRE(want.size() == n);
    RecordingReader r;
    REQUIRE(r.open(f.path));
    std::ostringstream out, ev;
    REQUIRE(export_csv(r, out, &ev) == n);

    std::istringstream in(out.str());
    std::string line;
    REQUIRE(std::getline(in, line));
    const std::vector<std::string> head = split(line);
    REQUIRE(head.size() == 1 + kTickFieldCount);
    REQUIRE(head[0] == "t[s]");
    CHECK(head[1] == "tick");
    CHECK(head[2] == "t_ns[ns]");
    CHECK(head[5] == "ai0[code]");
    CHECK(head[12] == "acc[m/s^2]");
    CHECK(head[24] == "state[enum]");
    CHECK(head[29] == "saturated[flag]");
    CHECK(head[31] == "road_cmd[m]");
    std::size_t row = 0, mismatches = 0;
    while (std::getline(in, line)) {
        REQUIRE(row < n);
        const std::vector<std::string> cells = split(line);
        REQUIRE(cells.size() == head.size());
        const double t = parse<double>(cells[0]);
        if (bits<std::uint64_t>(t) != bits<std::uint64_t>(seconds_since(want[row].t_ns, want[0].t_ns))) ++mismatches;
        for (std::size_t k = 0; k < kTickFieldCount; ++k)
            if (!cell_matches(tick_fields()[k], want[row], cells[k + 1])) {
                ++mismatches;
                UNSCOPED_INFO("row " << row << " column " << head[k + 1] << ": " << cells[k + 1]);
            }
        ++row;
    }
    REQUIRE(row == n);
    REQUIRE(mismatches == 0);
    // Nominal times print as their decimals: tick 1 is 1 ms after tick 0.
    REQUIRE(split(out.str().substr(out.str().find('\n') + 1)).at(0) == "0");
    std::istringstream rows(out.str());
    std::getline(rows, line);
    std::getline(rows, line);
    std::getline(rows, line);
    REQUIRE(split(line)[0] == "0.001");
    REQUIRE(ev.str() ==
            "tick,t[s],kind,text\n"
            "100,0,record_start,\"start, \"\"quoted\"\"\nand a second line\"\n"
            "400,0.3,record_stop,\"stop\"\n");
}

TEST_CASE("export: an event's time is its tick's, else the nearest tick's plus the ticks at rate_hz", "[export][events]") {
    const std::uint64_t ticks[] = {10, 11, 13, 20};
    const std::int64_t t_ns[] = {1'000'000'000, 1'001'000'000, 1'003'500'000, 1'010'000'000};
    const std::vector<EventRecord> ev = {make_event(13, EventKind::Note, "on a tick"),
                                         make_event(12, EventKind::Note, "missing: nearest earlier"),
                                         make_event(19, EventKind::Note, "missing: nearest later"),
                                         make_event(25, EventKind::Note, "after the last"),
                                         make_event(2, EventKind::Note, "before the first"),
                                         make_event(7, static_cast<EventKind>(200), "unknown kind")};
    const auto got = timed_events(ev, ticks, t_ns, 4, 1000.0);
    REQUIRE(got.size() == ev.size());
    CHECK(got[0].t == Approx(0.0035).epsilon(0));
    CHECK(got[1].t == Approx(0.002));
    CHECK(got[2].t == Approx(0.009));
    CHECK(got[3].t == Approx(0.015));
    CHECK(got[4].t == Approx(-0.008));
    CHECK(got[0].text == "on a tick");
    CHECK(event_kind_name(got[5].kind) == "200");
    // Without a rate only the recorded ticks have a time; without ticks none has.
    const auto norate = timed_events(ev, ticks, t_ns, 4, 0.0);
    CHECK(norate[0].t == Approx(0.0035));
    CHECK(std::isnan(norate[1].t));
    CHECK(std::isnan(timed_events(ev, nullptr, nullptr, 0, 1000.0)[0].t));
    // Out-of-order tick numbers still find their tick.
    const std::uint64_t shuffled[] = {20, 10, 13, 11};
    const std::int64_t shuffled_ns[] = {1'010'000'000, 1'000'000'000, 1'003'500'000, 1'001'000'000};
    CHECK(timed_events(ev, shuffled, shuffled_ns, 4, 1000.0)[0].t == Approx(-0.0065));
    std::ostringstream csv;
    write_events_csv(csv, norate);
    CHECK(csv.str().find("\n12,,note,\"missing: nearest earlier\"\n") != std::string::npos);
    CHECK(header_rate_hz(R"({"rate_hz": 500})") == 500.0);
    CHECK(header_rate_hz("{not json") == 0.0);
    CHECK(header_rate_hz(R"({"rate_hz": -1})") == 0.0);
    CHECK(seconds_since(std::numeric_limits<std::int64_t>::max(), std::numeric_limits<std::int64_t>::min()) ==
          Approx(1.8446744e10));
}

TEST_CASE("export: MAT strings are valid UTF-8 of single MATLAB characters", "[export][mat]") {
    std::size_t chars = 0;
    CHECK(mat_safe_utf8("plain", chars) == "plain");
    CHECK(chars == 5);
    CHECK(mat_safe_utf8("d\xC3\xA9j\xC3\xA0 \xE2\x82\xAC", chars) == "d\xC3\xA9j\xC3\xA0 \xE2\x82\xAC");
    CHECK(chars == 6);
    // A cut sequence, a stray continuation byte, an overlong form, a surrogate, a character
    // beyond the BMP: each becomes one U+FFFD.
    CHECK(mat_safe_utf8("a\xC3", chars) == "a\xEF\xBF\xBD");
    CHECK(chars == 2);
    CHECK(mat_safe_utf8("\x80x", chars) == "\xEF\xBF\xBDx");
    CHECK(mat_safe_utf8("\xC0\xAF", chars) == "\xEF\xBF\xBD\xEF\xBF\xBD");
    CHECK(mat_safe_utf8("\xED\xA0\x80", chars) == "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD");
    CHECK(mat_safe_utf8("\xF0\x9F\x98\x80!", chars) == "\xEF\xBF\xBD!");
    CHECK(chars == 2);
    CHECK(mat_safe_utf8("", chars).empty());
    CHECK(chars == 0);
}

TEST_CASE("export: export_mat writes a MAT v5 file, and says why it could not", "[export][mat]") {
    TempFile rec("export-mat-rec"), mat("export-mat");
    write_recording(rec.path, 40);
    RecordingReader r;
    REQUIRE(r.open(rec.path));
    MatExportResult res;
    REQUIRE(export_mat(r, mat.path, res));
    CHECK(res.ticks == 40);
    REQUIRE(res.events.size() == 2);
    CHECK(res.events[1].t == Approx(0.04));
    const std::string bytes = slurp(mat.path);
    REQUIRE(bytes.size() > 128 + 40 * mat_bytes_per_tick());
    CHECK(bytes.rfind("MATLAB 5.0 MAT-file", 0) == 0);

    RecordingReader r2;
    REQUIRE(r2.open(rec.path));
    MatExportResult bad;
    CHECK_FALSE(export_mat(r2, rec.path + ".no-such-dir/x.mat", bad));
    CHECK(bad.error == "No such file or directory");
    // t, tick, t_ns, counters, codes, 13 float64 fields + 2 float32 widened + road_cmd, enums, counts, flag.
    CHECK(mat_bytes_per_tick() == 8 + 8 + 8 + 2 * 4 + 4 * 4 + 16 * 8 + 4 * 1 + 4 + 1 + 4);
    CHECK(mat_max_ticks() * mat_bytes_per_tick() < (std::uint64_t{1} << 31));
}

TEST_CASE("export: the command writes CSV, MAT and events, and exits 0 on an intact recording", "[export][command]") {
    TempFile rec("export-cmd-rec"), csv("export-cmd.csv"), mat("export-cmd.mat"), ev("export-cmd-ev.csv");
    write_recording(rec.path, 50);
    REQUIRE(run_export(rec.path, csv.path, mat.path, ev.path) == kExitOk);
    const std::string text = slurp(csv.path);
    CHECK(std::count(text.begin(), text.end(), '\n') == 51);
    CHECK(slurp(ev.path).rfind("tick,t[s],kind,text\n100,0,record_start,", 0) == 0);
    CHECK(slurp(mat.path).rfind("MATLAB 5.0 MAT-file", 0) == 0);
    // The same CSV as export_csv's, and the same events from the MAT path as from the CSV's.
    RecordingReader r;
    REQUIRE(r.open(rec.path));
    std::ostringstream want, want_ev;
    export_csv(r, want, &want_ev);
    CHECK(text == want.str());
    CHECK(slurp(ev.path) == want_ev.str());
    TempFile ev2("export-cmd-ev2.csv");
    REQUIRE(run_export(rec.path, csv.path, "", ev2.path) == kExitOk);
    CHECK(slurp(ev2.path) == want_ev.str());
    const auto dir = std::filesystem::path(csv.path).parent_path().string();
    CHECK(files_like(dir, std::filesystem::path(csv.path).filename().string() + ".tmp-").empty());
    // Files are created with the usual permissions (umask), not a temporary file's 0600.
    struct stat st {};
    REQUIRE(::stat(csv.path.c_str(), &st) == 0);
    const mode_t mask = ::umask(0);
    ::umask(mask);
    CHECK((st.st_mode & 0777) == (0666 & ~mask));
}

TEST_CASE("export: a torn or corrupt recording exports what it holds and exits 1", "[export][command]") {
    TempFile rec("export-torn-rec"), torn("export-torn"), corrupt("export-corrupt"), csv("export-torn.csv");
    write_recording(rec.path, 100);
    const auto bytes = suspd::test::read_bytes(rec.path);
    suspd::test::write_bytes(torn.path, bytes, bytes.size() - 10);
    REQUIRE(run_export(torn.path, csv.path) == kExitRecordingDamaged);
    RecordingReader r;
    REQUIRE(r.open(torn.path));
    std::ostringstream want;
    export_csv(r, want);
    CHECK(r.status().tail == TailState::Torn);
    CHECK(slurp(csv.path) == want.str());

    auto flipped = bytes;
    flipped[bytes.size() / 2] ^= 0x55;  // a block in the middle fails its CRC
    suspd::test::write_bytes(corrupt.path, flipped, flipped.size());
    TempFile mat("export-corrupt.mat");
    REQUIRE(run_export(corrupt.path, "", mat.path) == kExitRecordingDamaged);
    CHECK(slurp(mat.path).rfind("MATLAB 5.0 MAT-file", 0) == 0);
}

TEST_CASE("export: a file that is no recording, bad arguments and unwritable outputs exit 2 and leave no file",
          "[export][command]") {
    TempFile rec("export-bad-rec"), text("export-text"), csv("export-bad.csv");
    write_recording(rec.path, 10);
    {
        std::ofstream(text.path) << "tick,t_ns\n1,2\n";
    }
    CHECK(run_export(text.path, csv.path) == kExitBadInput);
    CHECK_FALSE(std::filesystem::exists(csv.path));
    CHECK(run_export(rec.path + ".missing", csv.path) == kExitBadInput);
    CHECK(run_export(rec.path, "") == kExitBadInput);                   // neither --csv nor --mat
    CHECK(run_export(rec.path, "", "", csv.path) == kExitBadInput);     // --events alone
    CHECK(run_export(rec.path, "", "-") == kExitBadInput);              // a MAT file on stdout
    CHECK(run_export(rec.path, "-", "", "-") == kExitBadInput);         // two outputs on stdout
    CHECK(run_export(rec.path, csv.path, "", csv.path) == kExitBadInput);  // one file twice
    CHECK(run_export(rec.path, rec.path) == kExitBadInput);             // the recording itself
    CHECK(std::filesystem::file_size(rec.path) > 1000);
    CHECK_FALSE(std::filesystem::exists(csv.path));
    // An output in a directory that does not exist; an output that is a directory (its
    // temporary file is made beside it, then the rename fails and it is removed).
    CHECK(run_export(rec.path, rec.path + ".no-dir/out.csv") == kExitBadInput);
    CHECK(run_export(rec.path, "", rec.path + ".no-dir/out.mat") == kExitBadInput);
    TempFile dir("export-dir");
    std::filesystem::create_directory(dir.path);
    CHECK(run_export(rec.path, dir.path) == kExitBadInput);
    CHECK(run_export(rec.path, "", dir.path) == kExitBadInput);
    CHECK(run_export(rec.path, csv.path, "", dir.path) == kExitBadInput);
    CHECK_FALSE(std::filesystem::exists(csv.path));  // nothing half done under the final name
    const auto parent = std::filesystem::path(dir.path).parent_path().string();
    CHECK(files_like(parent, std::filesystem::path(dir.path).filename().string() + ".tmp-").empty());
    CHECK(files_like(parent, std::filesystem::path(csv.path).filename().string() + ".tmp-").empty());
    std::filesystem::remove_all(dir.path);
    // An existing output is replaced only by a complete export.
    {
        std::ofstream(csv.path) << "old\n";
    }
    CHECK(run_export(text.path, csv.path) == kExitBadInput);
    CHECK(slurp(csv.path) == "old\n");
    CHECK(run_export(rec.path, csv.path) == kExitOk);
    CHECK(slurp(csv.path).rfind("t[s],tick,", 0) == 0);
}
