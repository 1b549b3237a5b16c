// The recording writer: header, CRC-checked blocks, roll back of failed writes, flush and sync.
#include "suspd/recording/recording.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "byte_order.hpp"

namespace suspd::daemon {

using namespace detail;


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
    last_cause_ = err != 0 ? errno_text(err) : what;
    last_error_ = path_ + ": " + what + (err != 0 ? ": " + errno_text(err) : std::string());
    if (error_.empty()) error_ = last_error_;  // the first error is the informative one
    return false;
}

bool RecordingWriter::open(const std::string& path, std::string_view header_json, OpenMode mode) {
    if (is_open()) close();
    path_ = path;
    error_.clear();
    last_error_.clear();
    last_cause_.clear();
    ticks_.clear();
    events_.clear();
    ticks_written_ = events_written_ = blocks_written_ = 0;
    write_errors_ = lost_blocks_ = lost_ticks_ = lost_events_ = syncs_ = sync_errors_ = 0;
    good_offset_ = 0;
    dirty_tail_ = failing_ = false;
    last_sync_ok_ = true;
    if (header_json.size() > kMaxHeaderJsonBytes) return fail("header JSON too large", 0);

    const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (mode == OpenMode::CreateNew ? O_EXCL : O_TRUNC);
    fd_ = ::open(path.c_str(), flags, 0644);
    if (fd_ < 0) {
        const int err = errno;
        return fail(err == EEXIST ? "refusing to overwrite an existing recording" : "open", err);
    }
    if (!write_header(header_json)) {
        // No half header left behind: a file we created goes, one we truncated stays empty.
        if (mode == OpenMode::CreateNew) ::unlink(path.c_str());
        else (void)::ftruncate(fd_, 0);
        ::close(fd_);
        fd_ = -1;
        return false;
    }
    return true;
}

bool RecordingWriter::write_header(std::string_view header_json) {
    const auto json_len = static_cast<std::uint32_t>(header_json.size());
    std::vector<unsigned char> h(8 + 16 + json_len + 4);
    std::memcpy(h.data(), kFileMagic, 8);
    put_u32(&h[8], kFormatVersion);
    put_u32(&h[12], static_cast<std::uint32_t>(sizeof(TickRecord)));
    put_u32(&h[16], static_cast<std::uint32_t>(sizeof(EventRecord)));
    put_u32(&h[20], json_len);
    if (json_len != 0) std::memcpy(&h[24], header_json.data(), json_len);
    put_u32(&h[24 + json_len], crc32(&h[8], 16 + json_len));
    if (!write_all(h.data(), h.size())) return false;
    good_offset_ = h.size();
    return true;
}

bool RecordingWriter::write_all(const unsigned char* p, std::size_t n) {
    while (n > 0) {
        const ssize_t w = io_.write ? io_.write(fd_, p, n) : ::write(fd_, p, n);
        if (w < 0) {
            if (errno == EINTR) continue;
            return fail("write", errno);
        }
        if (w == 0) return fail("write made no progress", 0);
        p += w;
        n -= static_cast<std::size_t>(w);
    }
    return true;
}

// Cuts the file back to its last complete block and puts the file offset there, so a
// failed or short write leaves nothing behind and the next block follows the last good one.
bool RecordingWriter::roll_back() {
    dirty_tail_ = true;
    if (::ftruncate(fd_, static_cast<off_t>(good_offset_)) != 0)
        return fail("ftruncate after a failed write", errno);
    if (::lseek(fd_, static_cast<off_t>(good_offset_), SEEK_SET) != static_cast<off_t>(good_offset_))
        return fail("lseek after a failed write", errno);
    dirty_tail_ = false;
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
    // A roll back still owed: write nothing at an offset we are not sure of.
    bool ok = !dirty_tail_ || roll_back();
    // One write(2) per block keeps the window in which a kill leaves a partial block small.
    ok = ok && write_all(b, buf_.size());
    if (!ok) {
        if (!dirty_tail_) roll_back();
        ++write_errors_;
        ++lost_blocks_;
        failing_ = true;
        return false;
    }
    good_offset_ += buf_.size();
    ++blocks_written_;
    failing_ = false;
    return true;
}

// Writes the buffered records of one kind as a block and empties the buffer; on failure
// the records are lost either way (counted): the buffer must not grow without bound.
bool RecordingWriter::write_pending(BlockKind kind) {
    const bool ticks = kind == BlockKind::Ticks;
    const std::size_t n = ticks ? ticks_.size() : events_.size();
    if (n == 0) return true;
    const bool ok = ticks ? write_block(kind, ticks_.data(), static_cast<std::uint32_t>(n), sizeof(TickRecord))
                          : write_block(kind, events_.data(), static_cast<std::uint32_t>(n), sizeof(EventRecord));
    (ticks ? (ok ? ticks_written_ : lost_ticks_) : (ok ? events_written_ : lost_events_)) += n;
    if (ticks) ticks_.clear();
    else events_.clear();
    return ok;
}

bool RecordingWriter::append(const TickRecord& r) {
    ticks_.push_back(r);
    return ticks_.size() < block_ticks_ || write_pending(BlockKind::Ticks);
}

bool RecordingWriter::append(const EventRecord& e) {
    events_.push_back(e);
    return events_.size() < block_events_ || write_pending(BlockKind::Events);
}

bool RecordingWriter::flush(bool sync_too) {
    bool ok = write_pending(BlockKind::Ticks);
    ok = write_pending(BlockKind::Events) && ok;
    if (sync_too && is_open()) ok = sync() && ok;
    return ok;
}

bool RecordingWriter::sync() {
    if (!is_open()) return fail("sync of a closed recording", 0);
    const int r = io_.fdatasync ? io_.fdatasync(fd_) : ::fdatasync(fd_);
    last_sync_ok_ = r == 0;
    if (r != 0) {
        ++sync_errors_;
        return fail("fdatasync", errno);
    }
    ++syncs_;
    return true;
}

bool RecordingWriter::close(bool sync_too) {
    if (!is_open()) return error_.empty();
    bool ok = flush(sync_too);
    if (dirty_tail_ && !roll_back()) ok = false;  // one more try at cutting a partial block off
    if (::close(fd_) != 0) ok = fail("close", errno);
    fd_ = -1;
    return ok;
}

}  // namespace suspd::daemon
