// The recording file: what `suspd run/sim` write and `replay`, `report`, `export` read.
//
// Layout (integers little-endian; records are the host's bytes of the structs below,
// and the header states their sizes so a reader built with another layout refuses):
//
//   file header   "SUSPDREC"            8 bytes
//                 u32 format version    (kFormatVersion)
//                 u32 sizeof(TickRecord), u32 sizeof(EventRecord)  (176, 136 in version 3)
//                 u32 json length L, then L bytes of JSON (config, gains, backend, rate,
//                 start time: whatever the caller passes)
//                 u32 CRC32 of everything after the magic up to here
//   blocks        u32 block magic       (kBlockMagic, "SBLK")
//                 u16 kind (BlockKind), u16 reserved (0)
//                 u32 count, u32 payload bytes (= count * record size)
//                 payload
//                 u32 CRC32 of kind..payload (the 12 header bytes after the magic, then the payload)
//
// Each block is written with a single write(2), so a writer killed at any instant
// leaves a file whose blocks are all complete except possibly the last. A write that
// fails or comes up short (disk full, EFBIG, EIO) is rolled back: the writer truncates
// the file to the end of the last complete block and goes on with the next block, so a
// failing disk costs the blocks it refused and leaves no partial block behind.
// The reader verifies magic, length and CRC; past a bad block (left by an older writer,
// or damaged on disk) it scans forward for the next block that verifies, reports the
// bytes it skipped as gaps, and says at the end whether the file ended mid-block (torn).
//
// Versions: 3 appended `road_cmd` to TickRecord (176 bytes); 2 is the same file with the
// 168-byte record before it. The writer writes 3; the reader reads 3 and 2, widening each
// version-2 tick to a TickRecord (its 168 bytes, road_cmd = 0), so every reader of
// recordings sees one struct whatever the file's version.
#pragma once
#include <cstddef>
#include <cstdint>
#include <fstream>  // kept: users of this header have long relied on it
#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <sys/types.h>

#include "suspd/realtime/tick_record.hpp"

namespace suspd::daemon {

// ---- CRC-32 (IEEE 802.3, reflected 0xEDB88320; check value of "123456789" is 0xCBF43926)
// Incremental: crc32(b, nb, crc32(a, na)) == crc32(a+b, na+nb). Table-driven.
// \note Real-time: no allocation.
std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc = 0) noexcept;

// ---- Events: what happened at a tick, kept beside the ticks in the same file.
enum class EventKind : std::uint8_t {
    Note = 0,
    GainChange = 1,
    StateChange = 2,
    Fault = 3,
    RecordStart = 4,
    RecordStop = 5,
    Experiment = 6,  // an experiment's marks (experiment/segment_events.hpp gives the grammar)
};
const char* to_string(EventKind k) noexcept;

struct EventRecord {
    static constexpr std::size_t kTextSize = 120;
    std::uint64_t tick = 0;
    EventKind kind = EventKind::Note;
    std::uint8_t reserved[7] = {0, 0, 0, 0, 0, 0, 0};  // explicit, so no padding byte goes to disk unset
    char text[kTextSize] = {};                        // NUL-terminated, truncated to fit
};
static_assert(std::is_trivially_copyable_v<EventRecord>);
static_assert(sizeof(EventRecord) == 8 + 8 + EventRecord::kTextSize, "no hidden padding");

// Builds an event; text longer than kTextSize-1 bytes is cut (on a byte boundary).
// \note Real-time: no allocation.
EventRecord make_event(std::uint64_t tick, EventKind kind, std::string_view text) noexcept;
// The event's text up to its NUL (never past the array).
std::string_view event_text(const EventRecord& e) noexcept;

// ---- Format constants
inline constexpr char kFileMagic[8] = {'S', 'U', 'S', 'P', 'D', 'R', 'E', 'C'};
inline constexpr std::uint32_t kFormatVersion = 3;  // 3: TickRecord gained `road_cmd` (176 bytes)
inline constexpr std::uint32_t kOldestFormatVersion = 2;  // the oldest the reader still reads
inline constexpr std::size_t kTickRecordBytesV2 = 168;    // version 2's tick record: TickRecord up to road_cmd
inline constexpr std::uint32_t kBlockMagic = 0x4B4C4253u;  // bytes "SBLK" in the file
inline constexpr std::size_t kBlockHeaderBytes = 16;       // magic, kind, reserved, count, payload bytes
inline constexpr std::size_t kBlockTrailerBytes = 4;       // CRC
inline constexpr std::uint32_t kMaxBlockRecords = 1u << 16;     // sanity bound the reader enforces
inline constexpr std::uint32_t kMaxHeaderJsonBytes = 16u << 20; // 16 MiB
inline constexpr int kMaxHeaderJsonDepth = 64;                  // nesting the reader accepts
// The deepest nesting of [ and { in a JSON text, outside strings (no validation otherwise).
int json_depth(std::string_view json) noexcept;

enum class BlockKind : std::uint16_t { Ticks = 1, Events = 2 };

// ---- Writer (not real-time: it does file I/O; the Recorder runs it on its own thread)

// The system calls the writer makes on its file descriptor; empty members mean the real
// ones. A seam for tests (a disk that fails, then recovers) - both set errno on failure
// as the real calls do.
struct WriterIo {
    std::function<ssize_t(int fd, const void* data, std::size_t n)> write;  // ::write
    std::function<int(int fd)> fdatasync;                                   // ::fdatasync
};

class RecordingWriter {
public:
    enum class OpenMode { CreateNew, Truncate };  // CreateNew refuses to overwrite a file

    // Up to block_ticks ticks / block_events events per block (clamped to 1..kMaxBlockRecords).
    explicit RecordingWriter(std::size_t block_ticks = 256, std::size_t block_events = 32);
    ~RecordingWriter();  // close()
    RecordingWriter(const RecordingWriter&) = delete;
    RecordingWriter& operator=(const RecordingWriter&) = delete;

    // Creates the file and writes the header. False with error() on failure.
    bool open(const std::string& path, std::string_view header_json,
              OpenMode mode = OpenMode::CreateNew);
    bool is_open() const noexcept { return fd_ >= 0; }
    // Replaces the system calls used from now on (test seam; see WriterIo).
    void set_io(WriterIo io) { io_ = std::move(io); }

    // Buffer one record; a full buffer is written out as a block. False if that write
    // failed: the block's records are lost and counted, the file is cut back to its last
    // complete block, and the next block is tried as if nothing had happened.
    bool append(const TickRecord& r);
    bool append(const EventRecord& e);
    // Writes the pending (partial) blocks; with sync, fdatasync(2)s the file too.
    bool flush(bool sync = false);
    // fdatasync(2) now. False (counted, see last_sync_ok()) if it failed.
    bool sync();
    // flush(sync) and close; idempotent. False if that flush, sync or close failed (an
    // earlier failed block shows in write_errors() and error()).
    bool close(bool sync = true);

    std::uint64_t ticks_written() const noexcept { return ticks_written_; }   // in complete blocks
    std::uint64_t events_written() const noexcept { return events_written_; }
    std::uint64_t blocks_written() const noexcept { return blocks_written_; }
    std::size_t pending_ticks() const noexcept { return ticks_.size(); }
    std::size_t pending_events() const noexcept { return events_.size(); }
    // The file's length up to the end of its last complete block (the header's end at first).
    std::uint64_t good_offset() const noexcept { return good_offset_; }

    // Failed block writes since open(), and what they cost (records refused, not on disk).
    std::uint64_t write_errors() const noexcept { return write_errors_; }
    std::uint64_t lost_blocks() const noexcept { return lost_blocks_; }
    std::uint64_t lost_ticks() const noexcept { return lost_ticks_; }
    std::uint64_t lost_events() const noexcept { return lost_events_; }
    // True while the latest block write failed; the next block that lands clears it.
    bool failing() const noexcept { return failing_; }
    std::uint64_t syncs() const noexcept { return syncs_; }  // successful fdatasyncs
    std::uint64_t sync_errors() const noexcept { return sync_errors_; }
    bool last_sync_ok() const noexcept { return last_sync_ok_; }  // true before the first sync

    const std::string& error() const noexcept { return error_; }  // the first error since open()
    const std::string& last_error() const noexcept { return last_error_; }  // the latest
    // The latest error's cause without the path (e.g. "No space left on device").
    const std::string& last_cause() const noexcept { return last_cause_; }
    const std::string& path() const noexcept { return path_; }

private:
    bool write_header(std::string_view header_json);
    bool write_pending(BlockKind kind);
    bool write_block(BlockKind kind, const void* records, std::uint32_t count, std::size_t record_size);
    bool write_all(const unsigned char* p, std::size_t n);
    bool roll_back();
    bool fail(const std::string& what, int err);

    std::size_t block_ticks_, block_events_;
    std::vector<TickRecord> ticks_;
    std::vector<EventRecord> events_;
    std::vector<unsigned char> buf_;  // one encoded block, reserved at construction
    WriterIo io_;
    int fd_ = -1;
    std::string path_, error_, last_error_, last_cause_;
    std::uint64_t ticks_written_ = 0, events_written_ = 0, blocks_written_ = 0;
    std::uint64_t good_offset_ = 0;
    bool dirty_tail_ = false;  // a roll back failed: the file may hold bytes past good_offset_
    bool failing_ = false, last_sync_ok_ = true;
    std::uint64_t write_errors_ = 0, lost_blocks_ = 0, lost_ticks_ = 0, lost_events_ = 0;
    std::uint64_t syncs_ = 0, sync_errors_ = 0;
};

// ---- Reader
// How the file ends, after the last verified block (gaps before it are in ReadStatus::gaps).
enum class TailState {
    Clean,    // the file ends exactly after a complete, verified block (or the header)
    Torn,     // the file ends inside a block: a writer stopped mid-write (killed, disk full)
    Corrupt,  // the file ends with bytes that are no block (bad magic, impossible length,
              // wrong CRC) and no verified block follows them
};
const char* to_string(TailState t) noexcept;

// Bytes the reader skipped: a damaged or partial block, up to the next block that
// verifies (or, at the very end, up to the block the file ends inside: tail Torn there).
struct Gap {
    std::uint64_t offset = 0;  // file offset of the first byte skipped (the bad block's start)
    std::uint64_t bytes = 0;   // how many: reading resumed at offset + bytes
    std::string reason;        // what was wrong at offset: "bad block magic", "impossible block
                               // length", "CRC mismatch in the block", "file ends inside the block"
};

struct ReadStatus {
    std::uint64_t blocks = 0;         // complete verified blocks read so far
    std::uint64_t ticks = 0;          // records in them
    std::uint64_t events = 0;
    std::uint64_t skipped_blocks = 0; // verified blocks of a kind this reader does not know
    std::vector<Gap> gaps;            // damaged regions skipped so far, in file order
    std::uint64_t gap_bytes = 0;      // their total length
    bool finished = false;            // no more blocks will be returned
    TailState tail = TailState::Clean;  // meaningful once finished
    std::uint64_t tail_offset = 0;    // file offset of the first byte not accepted at the end
    std::string message;              // why reading stopped, when not Clean
};

struct RecordingBlock {
    BlockKind kind = BlockKind::Ticks;
    std::uint64_t offset = 0;         // file offset of the block's magic
    std::vector<TickRecord> ticks;    // filled when kind == Ticks
    std::vector<EventRecord> events;  // filled when kind == Events
};

class RecordingReader {
public:
    RecordingReader() = default;
    ~RecordingReader();
    RecordingReader(RecordingReader&& other) noexcept;
    RecordingReader& operator=(RecordingReader&& other) noexcept;
    RecordingReader(const RecordingReader&) = delete;
    RecordingReader& operator=(const RecordingReader&) = delete;

    // Reads and verifies the file header. False with error() if it is not a readable
    // recording (wrong magic, a version other than 2 or 3, record sizes other than that
    // version's, torn or corrupt header).
    bool open(const std::string& path);
    const std::string& error() const noexcept { return error_; }

    // The header JSON as the file holds it (a version-2 file's layout lists no road_cmd).
    const std::string& header_json() const noexcept { return header_json_; }
    // The file's version: 3, or 2 (its ticks come back widened, road_cmd = 0).
    std::uint32_t format_version() const noexcept { return version_; }
    // Bytes of one tick record in the file: sizeof(TickRecord), or kTickRecordBytesV2.
    std::size_t file_tick_bytes() const noexcept { return tick_bytes_; }

    // The next complete verified block. False when there is none (see status()). A bad
    // block is skipped: the reader scans on, byte by byte, for the next block whose
    // header and CRC verify, and notes the skipped bytes in status().gaps. Memory stays
    // bounded by one block and a 64 KiB scan window, whatever the file's size.
    bool next_block(RecordingBlock& out);
    // Calls on_tick / on_event (either may be empty) for every record of the remaining
    // blocks, in file order. Returns status().
    const ReadStatus& for_each(const std::function<void(const TickRecord&)>& on_tick,
                               const std::function<void(const EventRecord&)>& on_event);
    const ReadStatus& status() const noexcept { return status_; }

private:
    enum class Verdict { Ok, End, Torn, Bad };
    struct Check {
        Verdict verdict = Verdict::End;
        std::uint32_t count = 0, bytes = 0;  // of a verified block (payload in payload_)
        BlockKind kind = BlockKind::Ticks;
        std::string why;                     // for Torn and Bad
    };
    bool open_header();
    bool parse_block_header(const unsigned char* h, Check& c) const;
    Check check_block(std::uint64_t at);
    bool resync(const Check& bad);
    bool stop(TailState t, std::uint64_t offset, std::string why);
    std::size_t read_at(std::uint64_t at, unsigned char* p, std::size_t n);

    int fd_ = -1;
    std::string path_, error_, header_json_;
    std::uint32_t version_ = 0;
    std::size_t tick_bytes_ = sizeof(TickRecord);  // the file's tick record size
    std::uint64_t offset_ = 0;
    std::vector<unsigned char> payload_, window_;
    ReadStatus status_;
};

// ---- Export (`suspd export`; docs/recording.md, "Exports"). The MAT file is
// suspd/recording/mat_export.hpp; what both share is here.

// A tick column's name with its unit: `name[unit]` (x_chassis[m], ai0[code], state[enum]),
// or the bare name for a field without unit ("-": tick).
std::string csv_column_name(std::string_view name, std::string_view unit);
// The tick columns export_csv writes, in order: "t[s]" (seconds from the first tick
// read), then one per field of the field table (record_fields.hpp), in its order.
const std::vector<std::string_view>& csv_columns();

// Seconds from t0_ns to t_ns, (t_ns - t0_ns) / 1e9 correctly rounded (no overflow for
// any pair of int64).
double seconds_since(std::int64_t t_ns, std::int64_t t0_ns) noexcept;
// The header JSON's rate_hz, or 0 when it has none (or the JSON does not parse).
double header_rate_hz(std::string_view header_json) noexcept;

// An event as exported: its tick's time in seconds from the first tick read. That is the
// tick record with the event's tick number when the file holds it; else the nearest
// recorded tick's time plus the tick difference at the header's rate_hz; NaN when there
// are no ticks or no rate.
struct ExportedEvent {
    std::uint64_t tick = 0;
    double t = 0.0;
    EventKind kind = EventKind::Note;
    std::string text;  // the record's bytes up to its NUL (not always valid UTF-8)
};
// The events with their times, in file order; ticks and t_ns are the tick records' columns
// in file order (n of each), t_ns[0] being the time origin.
std::vector<ExportedEvent> timed_events(const std::vector<EventRecord>& events, const std::uint64_t* ticks,
                                        const std::int64_t* t_ns, std::size_t n, double rate_hz);
// The kind's name (to_string), or its code in decimal for a kind this build does not know.
std::string event_kind_name(EventKind k);
// The events CSV: a `tick,t[s],kind,text` row of names, then one row per event; t empty
// when NaN; text always quoted, quotes doubled (RFC 4180).
void write_events_csv(std::ostream& out, const std::vector<ExportedEvent>& events);

// The ticks CSV: a row of column names (csv_columns()), then one row per tick of the
// remaining blocks, numbers in shortest round-trip form (std::to_chars: a float32 field as
// a float, so 0.1f is "0.1"), enums and flags as their integer codes, inf/-inf/nan as
// to_chars writes them (NaN payloads are not kept). With events_out, the events go there
// (write_events_csv) once all ticks are read. Returns the tick rows written;
// reader.status() tells whether the file was damaged. Stream errors are the caller's to check.
std::uint64_t export_csv(RecordingReader& reader, std::ostream& out, std::ostream* events_out = nullptr);

}  // namespace suspd::daemon
