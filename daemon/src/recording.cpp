// The recording file format: CRC-32, writer, verifying reader, CSV export.
#include "suspd/daemon/recording.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <ostream>
#include <system_error>

namespace suspd::daemon {

// Records go to disk as the host's bytes: the header carries their sizes, and this
// pins the layout the format version stands for. If one of these fires, TickRecord
// changed: bump kFormatVersion (old files then refuse to open instead of misreading).
static_assert(std::endian::native == std::endian::little, "the format is little-endian");
static_assert(sizeof(TickRecord) == 160, "TickRecord layout changed: bump kFormatVersion");
static_assert(sizeof(EventRecord) == 136);

namespace {

// ---- CRC-32 table, built at compile time from the reflected polynomial.
constexpr std::array<std::uint32_t, 256> make_crc_table() {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
        std::uint32_t c = i;
        for (int k = 0; k < 8; ++k) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
        t[i] = c;
    }
    return t;
}
constexpr auto kCrcTable = make_crc_table();

void put_u16(unsigned char* p, std::uint16_t v) noexcept {
    p[0] = static_cast<unsigned char>(v);
    p[1] = static_cast<unsigned char>(v >> 8);
}
void put_u32(unsigned char* p, std::uint32_t v) noexcept {
    for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}
std::uint16_t get_u16(const unsigned char* p) noexcept {
    return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t get_u32(const unsigned char* p) noexcept {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
    return v;
}

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

// Reads up to n bytes; returns how many were read (short only at end of file).
std::size_t read_up_to(std::ifstream& in, unsigned char* p, std::size_t n) {
    in.read(reinterpret_cast<char*>(p), static_cast<std::streamsize>(n));
    return static_cast<std::size_t>(in.gcount());
}

std::size_t record_size(BlockKind k) noexcept {
    switch (k) {
        case BlockKind::Ticks: return sizeof(TickRecord);
        case BlockKind::Events: return sizeof(EventRecord);
    }
    return 0;
}

}  // namespace

std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc) noexcept {
    const auto* p = static_cast<const unsigned char*>(data);
    crc = ~crc;
    for (std::size_t i = 0; i < n; ++i) crc = kCrcTable[(crc ^ p[i]) & 0xFFu] ^ (crc >> 8);
    return ~crc;
}

const char* to_string(EventKind k) noexcept {
    switch (k) {
        case EventKind::Note: return "note";
        case EventKind::GainChange: return "gain_change";
        case EventKind::StateChange: return "state_change";
        case EventKind::Fault: return "fault";
        case EventKind::RecordStart: return "record_start";
        case EventKind::RecordStop: return "record_stop";
    }
    return "unknown";
}

const char* to_string(TailState t) noexcept {
    switch (t) {
        case TailState::Clean: return "clean";
        case TailState::Torn: return "torn";
        case TailState::Corrupt: return "corrupt";
    }
    return "unknown";
}

EventRecord make_event(std::uint64_t tick, EventKind kind, std::string_view text) noexcept {
    EventRecord e;
    e.tick = tick;
    e.kind = kind;
    const std::size_t n = std::min(text.size(), EventRecord::kTextSize - 1);  // keep the NUL
    std::memcpy(e.text, text.data(), n);
    return e;
}

std::string_view event_text(const EventRecord& e) noexcept {
    const void* nul = std::memchr(e.text, '\0', EventRecord::kTextSize);
    const std::size_t n = nul ? static_cast<std::size_t>(static_cast<const char*>(nul) - e.text)
                              : EventRecord::kTextSize;
    return {e.text, n};
}

// ============================================================== writer

RecordingWriter::RecordingWriter(std::size_t block_ticks, std::size_t block_events)
    : block_ticks_(std::clamp<std::size_t>(block_ticks, 1, kMaxBlockRecords)),
      block_events_(std::clamp<std::size_t>(block_events, 1, kMaxBlockRecords)) {
    ticks_.reserve(block_ticks_);
    events_.reserve(block_events_);
    buf_.reserve(kBlockHeaderBytes + kBlockTrailerBytes +
                 std::max(block_ticks_ * sizeof(TickRecord), block_events_ * sizeof(EventRecord)));
}

RecordingWriter::~RecordingWriter() { close(false); }

bool RecordingWriter::fail(const std::string& what, int err) {
    error_ = path_ + ": " + what + (err != 0 ? ": " + errno_text(err) : std::string());
    return false;
}

bool RecordingWriter::open(const std::string& path, std::string_view header_json, OpenMode mode) {
    if (is_open()) close();
    path_ = path;
    error_.clear();
    ticks_.clear();
    events_.clear();
    ticks_written_ = events_written_ = blocks_written_ = 0;
    if (header_json.size() > kMaxHeaderJsonBytes) return fail("header JSON too large", 0);

    const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (mode == OpenMode::CreateNew ? O_EXCL : O_TRUNC);
    fd_ = ::open(path.c_str(), flags, 0644);
    if (fd_ < 0) {
        const int err = errno;
        return fail(err == EEXIST ? "refusing to overwrite an existing recording" : "open", err);
    }

    const auto json_len = static_cast<std::uint32_t>(header_json.size());
    std::vector<unsigned char> h(8 + 16 + json_len + 4);
    std::memcpy(h.data(), kFileMagic, 8);
    put_u32(&h[8], kFormatVersion);
    put_u32(&h[12], static_cast<std::uint32_t>(sizeof(TickRecord)));
    put_u32(&h[16], static_cast<std::uint32_t>(sizeof(EventRecord)));
    put_u32(&h[20], json_len);
    if (json_len != 0) std::memcpy(&h[24], header_json.data(), json_len);
    put_u32(&h[24 + json_len], crc32(&h[8], 16 + json_len));
    if (!write_all(h.data(), h.size())) {
        ::close(fd_);
        fd_ = -1;
        return false;
    }
    return true;
}

bool RecordingWriter::write_all(const unsigned char* p, std::size_t n) {
    while (n > 0) {
        const ssize_t w = ::write(fd_, p, n);
        if (w < 0) {
            if (errno == EINTR) continue;
            return fail("write", errno);
        }
        p += w;
        n -= static_cast<std::size_t>(w);
    }
    return true;
}

bool RecordingWriter::write_block(BlockKind kind, const void* records, std::uint32_t count,
                                  std::size_t rec_size) {
    if (!is_open()) return fail("write to a closed recording", 0);
    const std::size_t payload = std::size_t{count} * rec_size;
    buf_.resize(kBlockHeaderBytes + payload + kBlockTrailerBytes);
    unsigned char* b = buf_.data();
    put_u32(b, kBlockMagic);
    put_u16(b + 4, static_cast<std::uint16_t>(kind));
    put_u16(b + 6, 0);
    put_u32(b + 8, count);
    put_u32(b + 12, static_cast<std::uint32_t>(payload));
    std::memcpy(b + kBlockHeaderBytes, records, payload);
    // The CRC covers kind/count/length as well as the payload: a flipped count is caught too.
    put_u32(b + kBlockHeaderBytes + payload, crc32(b + 4, kBlockHeaderBytes - 4 + payload));
    // One write(2) per block keeps the window in which a kill leaves a partial block small.
    if (!write_all(b, buf_.size())) return false;
    ++blocks_written_;
    return true;
}

bool RecordingWriter::append(const TickRecord& r) {
    ticks_.push_back(r);
    if (ticks_.size() < block_ticks_) return true;
    const bool ok = write_block(BlockKind::Ticks, ticks_.data(),
                                static_cast<std::uint32_t>(ticks_.size()), sizeof(TickRecord));
    if (ok) ticks_written_ += ticks_.size();
    ticks_.clear();  // on failure the records are lost either way: don't grow without bound
    return ok;
}

bool RecordingWriter::append(const EventRecord& e) {
    events_.push_back(e);
    if (events_.size() < block_events_) return true;
    const bool ok = write_block(BlockKind::Events, events_.data(),
                                static_cast<std::uint32_t>(events_.size()), sizeof(EventRecord));
    if (ok) events_written_ += events_.size();
    events_.clear();
    return ok;
}

bool RecordingWriter::flush(bool sync) {
    bool ok = true;
    if (!ticks_.empty()) {
        const bool w = write_block(BlockKind::Ticks, ticks_.data(),
                                   static_cast<std::uint32_t>(ticks_.size()), sizeof(TickRecord));
        if (w) ticks_written_ += ticks_.size();
        ticks_.clear();
        ok = ok && w;
    }
    if (!events_.empty()) {
        const bool w = write_block(BlockKind::Events, events_.data(),
                                   static_cast<std::uint32_t>(events_.size()), sizeof(EventRecord));
        if (w) events_written_ += events_.size();
        events_.clear();
        ok = ok && w;
    }
    if (sync && is_open() && ::fdatasync(fd_) != 0) ok = fail("fdatasync", errno);
    return ok;
}

bool RecordingWriter::close(bool sync) {
    if (!is_open()) return error_.empty();
    bool ok = flush(sync);
    if (::close(fd_) != 0) ok = fail("close", errno);
    fd_ = -1;
    return ok;
}

// ============================================================== reader

bool RecordingReader::stop(TailState t, std::uint64_t offset, std::string why) {
    status_.finished = true;
    status_.tail = t;
    status_.tail_offset = offset;
    status_.message = std::move(why);
    return false;
}

bool RecordingReader::open(const std::string& path) {
    path_ = path;
    error_.clear();
    header_json_.clear();
    status_ = {};
    in_ = std::ifstream(path, std::ios::binary);
    if (!in_) {
        error_ = path + ": cannot open: " + errno_text(errno);
        return false;
    }
    unsigned char h[24];
    const std::size_t got = read_up_to(in_, h, sizeof h);
    // Judge the magic on what there is, so a short foreign file is "not a recording".
    if (std::memcmp(h, kFileMagic, std::min<std::size_t>(got, 8)) != 0) {
        error_ = path + ": not a suspd recording (bad magic)";
        return false;
    }
    if (got != sizeof h) {
        error_ = path + ": truncated header (not a complete recording header)";
        return false;
    }
    version_ = get_u32(h + 8);
    if (version_ != kFormatVersion) {
        error_ = path + ": format version " + std::to_string(version_) + ", this build reads version " +
                 std::to_string(kFormatVersion);
        return false;
    }
    const std::uint32_t tick_size = get_u32(h + 12), event_size = get_u32(h + 16);
    if (tick_size != sizeof(TickRecord) || event_size != sizeof(EventRecord)) {
        error_ = path + ": record sizes " + std::to_string(tick_size) + "/" + std::to_string(event_size) +
                 " differ from this build's " + std::to_string(sizeof(TickRecord)) + "/" +
                 std::to_string(sizeof(EventRecord));
        return false;
    }
    const std::uint32_t json_len = get_u32(h + 20);
    if (json_len > kMaxHeaderJsonBytes) {
        error_ = path + ": corrupt header (JSON length " + std::to_string(json_len) + ")";
        return false;
    }
    std::vector<unsigned char> rest(json_len + 4);
    if (read_up_to(in_, rest.data(), rest.size()) != rest.size()) {
        error_ = path + ": truncated header";
        return false;
    }
    const std::uint32_t crc = crc32(rest.data(), json_len, crc32(h + 8, 16));
    if (crc != get_u32(&rest[json_len])) {
        error_ = path + ": corrupt header (CRC mismatch)";
        return false;
    }
    header_json_.assign(reinterpret_cast<const char*>(rest.data()), json_len);
    offset_ = 24 + std::uint64_t{json_len} + 4;
    return true;
}

bool RecordingReader::next_block(RecordingBlock& out) {
    if (status_.finished || !in_.is_open()) return false;
    while (true) {
        const std::uint64_t start = offset_;
        unsigned char h[kBlockHeaderBytes];
        const std::size_t got = read_up_to(in_, h, sizeof h);
        if (got == 0) return stop(TailState::Clean, start, {});
        if (got < sizeof h)
            return stop(TailState::Torn, start, "file ends inside a block header at offset " +
                                                    std::to_string(start));
        if (get_u32(h) != kBlockMagic)
            return stop(TailState::Corrupt, start, "bad block magic at offset " + std::to_string(start));
        const auto kind = static_cast<BlockKind>(get_u16(h + 4));
        const std::uint32_t count = get_u32(h + 8), bytes = get_u32(h + 12);
        const std::size_t rec = record_size(kind);
        // Known kinds must hold exactly count records; unknown (newer) kinds only a sane length.
        const bool length_ok = count <= kMaxBlockRecords &&
                               (rec != 0 ? std::uint64_t{bytes} == std::uint64_t{count} * rec
                                         : bytes <= kMaxBlockRecords * sizeof(TickRecord));
        if (!length_ok)
            return stop(TailState::Corrupt, start, "impossible block length at offset " + std::to_string(start));
        payload_.resize(std::size_t{bytes} + kBlockTrailerBytes);
        if (read_up_to(in_, payload_.data(), payload_.size()) != payload_.size())
            return stop(TailState::Torn, start, "file ends inside the block at offset " + std::to_string(start));
        const std::uint32_t crc = crc32(payload_.data(), bytes, crc32(h + 4, kBlockHeaderBytes - 4));
        if (crc != get_u32(&payload_[bytes]))
            return stop(TailState::Corrupt, start, "CRC mismatch in the block at offset " + std::to_string(start));
        offset_ = start + kBlockHeaderBytes + bytes + kBlockTrailerBytes;
        status_.tail_offset = offset_;
        ++status_.blocks;

        out.kind = kind;
        out.offset = start;
        out.ticks.clear();
        out.events.clear();
        if (kind == BlockKind::Ticks) {
            out.ticks.resize(count);
            std::memcpy(out.ticks.data(), payload_.data(), bytes);
            status_.ticks += count;
            return true;
        }
        if (kind == BlockKind::Events) {
            out.events.resize(count);
            std::memcpy(out.events.data(), payload_.data(), bytes);
            status_.events += count;
            return true;
        }
        ++status_.skipped_blocks;  // verified but unknown: written by a newer build
    }
}

const ReadStatus& RecordingReader::for_each(const std::function<void(const TickRecord&)>& on_tick,
                                            const std::function<void(const EventRecord&)>& on_event) {
    RecordingBlock b;
    while (next_block(b)) {
        if (on_tick)
            for (const auto& t : b.ticks) on_tick(t);
        if (on_event)
            for (const auto& e : b.events) on_event(e);
    }
    return status_;
}

// ============================================================== CSV

const std::vector<std::string_view>& csv_columns() {
    static const std::vector<std::string_view> cols = {
        "tick",      "t_ns",      "counter0",   "counter1", "ai0",     "ai1",         "ai2",
        "ai3",       "x_chassis", "x_wheel",    "x_road",   "acc",     "x1",          "x2",
        "x3",        "x4",        "d1hat",      "d2hat",    "S",       "u_cmd",       "u_out",
        "latency_us", "compute_us", "state",    "controller", "fault", "daq_status", "overruns"};
    return cols;
}

namespace {

// Appends a number in shortest round-trip form (to_chars), so the CSV loses nothing.
template <class T>
void put_num(std::string& line, T v) {
    char tmp[32];
    const auto res = std::to_chars(tmp, tmp + sizeof tmp, v);
    line.append(tmp, res.ptr);
    line.push_back(',');
}

void put_row(std::string& line, const TickRecord& r) {
    line.clear();
    put_num(line, r.tick);
    put_num(line, r.t_ns);
    put_num(line, r.counter[0]);
    put_num(line, r.counter[1]);
    for (auto a : r.ai) put_num(line, a);
    for (double v : {r.x_chassis, r.x_wheel, r.x_road, r.acc, r.x1, r.x2, r.x3, r.x4, r.d1hat, r.d2hat,
                     r.S, r.u_cmd, r.u_out})
        put_num(line, v);
    put_num(line, r.latency_us);
    put_num(line, r.compute_us);
    put_num(line, static_cast<unsigned>(r.state));
    put_num(line, static_cast<unsigned>(r.controller));
    put_num(line, static_cast<unsigned>(r.fault));
    put_num(line, static_cast<unsigned>(r.daq_status));
    put_num(line, r.overruns);
    line.back() = '\n';  // the last comma ends the row
}

void put_event_row(std::string& line, const EventRecord& e) {
    line.clear();
    put_num(line, e.tick);
    line.append(to_string(e.kind));
    line.append(",\"");
    for (char c : event_text(e)) {
        if (c == '"') line.push_back('"');  // RFC 4180: a quote inside quotes is doubled
        line.push_back(c);
    }
    line.append("\"\n");
}

}  // namespace

std::uint64_t export_csv(RecordingReader& reader, std::ostream& out, std::ostream* events_out) {
    const auto& cols = csv_columns();
    for (std::size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cols[i];
    out << '\n';
    if (events_out) *events_out << "tick,kind,text\n";
    std::uint64_t rows = 0;
    std::string line;
    RecordingBlock b;
    while (reader.next_block(b)) {
        for (const auto& t : b.ticks) {
            put_row(line, t);
            out << line;
            ++rows;
        }
        if (events_out)
            for (const auto& e : b.events) {
                put_event_row(line, e);
                *events_out << line;
            }
    }
    return rows;
}

}  // namespace suspd::daemon
