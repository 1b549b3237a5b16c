// The verifying recording reader: header, blocks, resynchronisation past bad blocks, tail state.
#include "suspd/recording/recording.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

#include "byte_order.hpp"

namespace suspd::daemon {

using namespace detail;

namespace {
constexpr std::size_t kScanWindow = 64 * 1024;  // what the resync scan reads at a time
std::string at_offset(const std::string& why, std::uint64_t offset) {
    return why + " at offset " + std::to_string(offset);
}
}  // namespace

RecordingReader::~RecordingReader() {
    if (fd_ >= 0) ::close(fd_);
}

RecordingReader::RecordingReader(RecordingReader&& other) noexcept { *this = std::move(other); }

RecordingReader& RecordingReader::operator=(RecordingReader&& other) noexcept {
    if (this == &other) return *this;
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
    error_ = std::move(other.error_);
    header_json_ = std::move(other.header_json_);
    version_ = other.version_;
    tick_bytes_ = other.tick_bytes_;
    offset_ = other.offset_;
    payload_ = std::move(other.payload_);
    window_ = std::move(other.window_);
    status_ = std::move(other.status_);
    return *this;
}

// Reads up to n bytes at `at`; fewer only at the end of the file (a read error counts as the end).
std::size_t RecordingReader::read_at(std::uint64_t at, unsigned char* p, std::size_t n) {
    std::size_t got = 0;
    while (got < n) {
        const ssize_t r = ::pread(fd_, p + got, n - got, static_cast<off_t>(at + got));
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) break;
        got += static_cast<std::size_t>(r);
    }
    return got;
}

bool RecordingReader::stop(TailState t, std::uint64_t offset, std::string why) {
    status_.finished = true;
    status_.tail = t;
    status_.tail_offset = offset;
    status_.message = std::move(why);
    return false;
}

bool RecordingReader::open(const std::string& path) {
    if (fd_ >= 0) ::close(fd_);
    path_ = path;
    error_.clear();
    header_json_.clear();
    status_ = {};
    offset_ = 0;
    version_ = 0;
    tick_bytes_ = sizeof(TickRecord);
    // O_NONBLOCK: a FIFO given as a recording must not block the open until a writer comes.
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd_ < 0) {
        error_ = path + ": cannot open: " + errno_text(errno);
        return false;
    }
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
        error_ = path + (S_ISDIR(st.st_mode) ? ": a directory, not a recording" : ": not a regular file, not a recording");
        ::close(fd_);
        fd_ = -1;
        return false;
    }
    if (open_header()) return true;
    ::close(fd_);  // nothing past a bad header is worth reading
    fd_ = -1;
    return false;
}

bool RecordingReader::open_header() {
    unsigned char h[24];
    const std::size_t got = read_at(0, h, sizeof h);
    // Judge the magic on what there is, so a short foreign file is "not a recording".
    if (std::memcmp(h, kFileMagic, std::min<std::size_t>(got, 8)) != 0) {
        error_ = path_ + ": not a suspd recording (bad magic)";
        return false;
    }
    if (got != sizeof h) {
        error_ = path_ + ": truncated header (not a complete recording header)";
        return false;
    }
    version_ = get_u32(h + 8);
    if (version_ < kOldestFormatVersion || version_ > kFormatVersion) {
        error_ = path_ + ": format version " + std::to_string(version_) + ", this build reads versions " +
                 std::to_string(kOldestFormatVersion) + " to " + std::to_string(kFormatVersion);
        return false;
    }
    // Each version has its one tick size: version 2's is TickRecord's first 168 bytes.
    const std::size_t want_tick = version_ == 2 ? kTickRecordBytesV2 : sizeof(TickRecord);
    const std::uint32_t tick_size = get_u32(h + 12), event_size = get_u32(h + 16);
    if (tick_size != want_tick || event_size != sizeof(EventRecord)) {
        error_ = path_ + ": record sizes " + std::to_string(tick_size) + "/" + std::to_string(event_size) +
                 " differ from format version " + std::to_string(version_) + "'s " + std::to_string(want_tick) +
                 "/" + std::to_string(sizeof(EventRecord));
        return false;
    }
    tick_bytes_ = want_tick;
    const std::uint32_t json_len = get_u32(h + 20);
    if (json_len > kMaxHeaderJsonBytes) {
        error_ = path_ + ": corrupt header (JSON length " + std::to_string(json_len) + ")";
        return false;
    }
    std::vector<unsigned char> rest(json_len + 4);
    if (read_at(sizeof h, rest.data(), rest.size()) != rest.size()) {
        error_ = path_ + ": truncated header";
        return false;
    }
    const std::uint32_t crc = crc32(rest.data(), json_len, crc32(h + 8, 16));
    if (crc != get_u32(&rest[json_len])) {
        error_ = path_ + ": corrupt header (CRC mismatch)";
        return false;
    }
    header_json_.assign(reinterpret_cast<const char*>(rest.data()), json_len);
    // Every reader copies and walks the parsed header, recursively: a header nested deeper
    // than any this project writes (a handful of levels) is refused here, not a stack overflow later.
    if (json_depth(header_json_) > kMaxHeaderJsonDepth) {
        header_json_.clear();
        error_ = path_ + ": corrupt header (JSON nested deeper than " + std::to_string(kMaxHeaderJsonDepth) + " levels)";
        return false;
    }
    offset_ = sizeof h + std::uint64_t{json_len} + 4;
    return true;
}

// Judges a block header's 16 bytes: false (c.why says why) for a bad magic or an
// impossible length; true with kind, count and bytes filled in otherwise.
bool RecordingReader::parse_block_header(const unsigned char* h, Check& c) const {
    if (get_u32(h) != kBlockMagic) {
        c.why = "bad block magic";
        return false;
    }
    c.kind = static_cast<BlockKind>(get_u16(h + 4));
    c.count = get_u32(h + 8);
    c.bytes = get_u32(h + 12);
    const std::size_t rec = record_size(c.kind, tick_bytes_);
    // Known kinds must hold exactly count records; unknown (newer) kinds only a sane length.
    const bool length_ok = c.count <= kMaxBlockRecords &&
                           (rec != 0 ? std::uint64_t{c.bytes} == std::uint64_t{c.count} * rec
                                     : c.bytes <= kMaxBlockRecords * tick_bytes_);
    if (!length_ok) c.why = "impossible block length";
    return length_ok;
}

// Verifies the block starting at `at`; a verified block's payload is left in payload_.
RecordingReader::Check RecordingReader::check_block(std::uint64_t at) {
    Check c;
    unsigned char h[kBlockHeaderBytes];
    const std::size_t got = read_at(at, h, sizeof h);
    if (got == 0) return c;  // End
    auto verdict = [&c](Verdict v, const char* why) {
        c.verdict = v;
        c.why = why;
        return c;
    };
    if (got < sizeof h) return verdict(Verdict::Torn, "file ends inside a block header");
    if (!parse_block_header(h, c)) {
        c.verdict = Verdict::Bad;
        return c;
    }
    payload_.resize(std::size_t{c.bytes} + kBlockTrailerBytes);
    if (read_at(at + sizeof h, payload_.data(), payload_.size()) != payload_.size())
        return verdict(Verdict::Torn, "file ends inside the block");
    const std::uint32_t crc = crc32(payload_.data(), c.bytes, crc32(h + 4, kBlockHeaderBytes - 4));
    if (crc != get_u32(&payload_[c.bytes])) return verdict(Verdict::Bad, "CRC mismatch in the block");
    c.verdict = Verdict::Ok;
    return c;
}

// The block at offset_ failed: scan on from its second byte, a window at a time, for the
// next block magic whose header and CRC verify. Found: the bytes in between become a gap
// and reading goes on there. Not found: reading stops, torn or corrupt at the bad block
// (or torn at a later plausible block the file ends inside, with a gap before it).
bool RecordingReader::resync(const Check& bad) {
    const std::uint64_t from = offset_;
    std::uint64_t torn_at = 0;
    std::string torn_why;
    window_.resize(kScanWindow);
    std::uint64_t pos = from + 1;
    while (true) {
        const std::size_t got = read_at(pos, window_.data(), window_.size());
        for (std::size_t i = 0; i + 4 <= got; ++i) {
            if (window_[i] != 0x53 || get_u32(&window_[i]) != kBlockMagic) continue;  // "SBLK"
            Check quick;  // a header already in the window is judged there, without a read
            if (i + kBlockHeaderBytes <= got && !parse_block_header(&window_[i], quick)) continue;
            const std::uint64_t cand = pos + i;
            const Check c = check_block(cand);
            if (c.verdict == Verdict::Ok) {
                status_.gaps.push_back({from, cand - from, bad.why});
                status_.gap_bytes += cand - from;
                offset_ = cand;
                return true;
            }
            if (c.verdict == Verdict::Torn && torn_why.empty()) {
                torn_at = cand;
                torn_why = c.why;
            }
        }
        if (got < window_.size()) break;  // the window reached the end of the file
        pos += got - 3;                   // overlap: a magic across the boundary is seen whole
    }
    if (bad.verdict == Verdict::Bad && !torn_why.empty()) {
        status_.gaps.push_back({from, torn_at - from, bad.why});
        status_.gap_bytes += torn_at - from;
        return stop(TailState::Torn, torn_at, at_offset(torn_why, torn_at));
    }
    const TailState t = bad.verdict == Verdict::Torn ? TailState::Torn : TailState::Corrupt;
    return stop(t, from, at_offset(bad.why, from));
}

bool RecordingReader::next_block(RecordingBlock& out) {
    if (status_.finished || fd_ < 0) return false;
    while (true) {
        const std::uint64_t start = offset_;
        const Check c = check_block(start);
        if (c.verdict == Verdict::End) return stop(TailState::Clean, start, {});
        if (c.verdict != Verdict::Ok) {
            if (!resync(c)) return false;
            continue;  // offset_ is at a block that verifies
        }
        offset_ = start + kBlockHeaderBytes + c.bytes + kBlockTrailerBytes;
        status_.tail_offset = offset_;
        ++status_.blocks;

        out.kind = c.kind;
        out.offset = start;
        out.ticks.clear();
        out.events.clear();
        if (c.kind == BlockKind::Ticks) {
            out.ticks.resize(c.count);
            // A verified block may hold no record: then data() may be null, and memcpy must not see it.
            if (tick_bytes_ == sizeof(TickRecord)) {
                if (c.count != 0) std::memcpy(out.ticks.data(), payload_.data(), c.bytes);
            } else {
                // Version 2: each record is a prefix of TickRecord; the members it lacks
                // keep TickRecord's defaults (road_cmd = 0).
                for (std::uint32_t i = 0; i < c.count; ++i) {
                    out.ticks[i] = TickRecord{};
                    std::memcpy(&out.ticks[i], payload_.data() + std::size_t{i} * tick_bytes_, tick_bytes_);
                }
            }
            status_.ticks += c.count;
            return true;
        }
        if (c.kind == BlockKind::Events) {
            out.events.resize(c.count);
            if (c.count != 0) std::memcpy(out.events.data(), payload_.data(), c.bytes);
            status_.events += c.count;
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

}  // namespace suspd::daemon
