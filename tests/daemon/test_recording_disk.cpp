// A failing disk: the writer rolls back every failed or short block write, counts what it
// lost and goes on; the file never holds a partial block. Shown through the write seam,
// on a real file under RLIMIT_FSIZE (in a child), and on a real full tmpfs when mounting
// one is possible (root, or an unprivileged user namespace). And the reader resyncs past
// a partial block an older writer left mid-file.
#include <catch2/catch.hpp>

#include <sched.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "suspd/recording/recording.hpp"
#include "temp_file.hpp"

using namespace suspd::daemon;
using suspd::test::TempFile;

namespace {

TickRecord tick(std::uint64_t i) {
    TickRecord r;
    r.tick = i;
    r.t_ns = static_cast<std::int64_t>(i) * 1000;
    r.u_out = 0.25 * static_cast<double>(i);
    return r;
}

constexpr std::size_t block_bytes(std::size_t ticks) { return 16 + ticks * sizeof(TickRecord) + 4; }
constexpr std::size_t header_bytes(std::size_t json_len) { return 8 + 16 + json_len + 4; }

struct Contents {
    std::vector<std::uint64_t> ticks;
    ReadStatus status;
};
Contents read_back(const std::string& path) {
    Contents c;
    RecordingReader r;
    REQUIRE(r.open(path));
    c.status = r.for_each([&](const TickRecord& t) { c.ticks.push_back(t.tick); }, {});
    return c;
}

std::vector<std::uint64_t> range(std::uint64_t from, std::uint64_t to) {  // [from, to)
    std::vector<std::uint64_t> v;
    for (std::uint64_t i = from; i < to; ++i) v.push_back(i);
    return v;
}

// A disk that, while `full`, takes the first part of a block and then says ENOSPC: the
// partial write a real filling disk gives.
struct FillingDisk {
    bool full = false;
    bool took_part = false;
    WriterIo io() {
        WriterIo io;
        io.write = [this](int fd, const void* p, std::size_t n) -> ssize_t {
            if (!full) return ::write(fd, p, n);
            if (!took_part && n > 1) {
                took_part = true;
                return ::write(fd, p, n / 2);
            }
            took_part = false;
            errno = ENOSPC;
            return -1;
        };
        return io;
    }
};

}  // namespace

TEST_CASE("a writer whose writes fail then recover rolls each failed block back and goes on",
          "[recording][disk]") {
    TempFile f("recover");
    FillingDisk disk;
    RecordingWriter w(8, 4);
    w.set_io(disk.io());
    REQUIRE(w.open(f.path, "{}"));
    REQUIRE(w.good_offset() == header_bytes(2));
    for (std::uint64_t i = 0; i < 80; ++i) {  // 10 blocks of 8; blocks 3, 4, 5 meet a full disk
        disk.full = i / 8 >= 3 && i / 8 <= 5;
        const bool ok = w.append(tick(i));
        if (i % 8 == 7) {
            INFO("block " << i / 8);
            REQUIRE(ok == !disk.full);
            REQUIRE(w.failing() == disk.full);
            // The file holds complete blocks only, after every write, failed or not.
            REQUIRE(std::filesystem::file_size(f.path) == w.good_offset());
        }
    }
    REQUIRE(w.close());
    REQUIRE(w.write_errors() == 3);
    REQUIRE(w.lost_blocks() == 3);
    REQUIRE(w.lost_ticks() == 24);
    REQUIRE(w.ticks_written() == 56);
    REQUIRE(w.blocks_written() == 7);
    REQUIRE_FALSE(w.failing());
    REQUIRE(w.error() == f.path + ": write: No space left on device");  // the first error, kept
    REQUIRE(w.last_cause() == "No space left on device");

    const Contents c = read_back(f.path);
    REQUIRE(c.status.tail == TailState::Clean);
    REQUIRE(c.status.gaps.empty());  // nothing partial was left to skip
    REQUIRE(c.status.blocks == 7);
    std::vector<std::uint64_t> want = range(0, 24), later = range(48, 80);
    want.insert(want.end(), later.begin(), later.end());
    REQUIRE(c.ticks == want);
}

TEST_CASE("a failed event block and a failed flush are counted like tick blocks", "[recording][disk]") {
    TempFile f("events");
    FillingDisk disk;
    RecordingWriter w(8, 2);
    w.set_io(disk.io());
    REQUIRE(w.open(f.path, "{}"));
    disk.full = true;
    REQUIRE(w.append(make_event(1, EventKind::Note, "a")));
    REQUIRE_FALSE(w.append(make_event(2, EventKind::Note, "b")));  // the block of two fails
    REQUIRE(w.append(tick(3)));
    REQUIRE_FALSE(w.flush());  // the partial tick block fails
    REQUIRE(w.lost_events() == 2);
    REQUIRE(w.lost_ticks() == 1);
    REQUIRE(w.lost_blocks() == 2);
    disk.full = false;
    REQUIRE(w.append(tick(4)));
    REQUIRE(w.close());
    REQUIRE(w.write_errors() == 2);
    const Contents c = read_back(f.path);
    REQUIRE(c.status.tail == TailState::Clean);
    REQUIRE(c.ticks == std::vector<std::uint64_t>{4});
}

TEST_CASE("a failing fdatasync is reported and clears on the next good one", "[recording][disk]") {
    TempFile f("sync");
    bool fail_sync = true;
    RecordingWriter w(8, 4);
    WriterIo io;
    io.fdatasync = [&](int fd) {
        if (!fail_sync) return ::fdatasync(fd);
        errno = EIO;
        return -1;
    };
    w.set_io(io);
    REQUIRE(w.open(f.path, "{}"));
    REQUIRE(w.last_sync_ok());
    REQUIRE_FALSE(w.sync());
    REQUIRE_FALSE(w.last_sync_ok());
    REQUIRE(w.sync_errors() == 1);
    REQUIRE(w.error() == f.path + ": fdatasync: Input/output error");
    fail_sync = false;
    REQUIRE(w.sync());
    REQUIRE(w.last_sync_ok());
    REQUIRE(w.syncs() == 1);
    REQUIRE(w.close(true));
    REQUIRE(w.syncs() == 2);
}

TEST_CASE("a file size limit: the file is a clean prefix of complete blocks, the lost count is right, "
          "and writing resumes when the limit is lifted", "[recording][disk][rlimit]") {
    TempFile f("fsize");
    constexpr std::size_t kBlock = 8, kFull = 40, kAfter = 10;
    const std::size_t limit = header_bytes(2) + 5 * block_bytes(kBlock) + block_bytes(kBlock) / 2;
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {  // the limit is per process: only the child gets it
        ::close(fds[0]);
        ::signal(SIGXFSZ, SIG_IGN);  // so write(2) says EFBIG instead of killing us
        rlimit rl{};
        ::getrlimit(RLIMIT_FSIZE, &rl);
        const rlim_t hard = rl.rlim_max;
        rl.rlim_cur = limit;
        if (::setrlimit(RLIMIT_FSIZE, &rl) != 0) ::_exit(2);
        RecordingWriter w(kBlock, 4);
        if (!w.open(f.path, "{}")) ::_exit(3);
        std::uint64_t i = 0;
        for (; i < kFull * kBlock; ++i) w.append(tick(i));
        std::uint64_t r[8] = {w.blocks_written(), w.ticks_written(), w.lost_blocks(), w.lost_ticks(),
                              w.write_errors(), w.good_offset(), 0, 0};
        rl.rlim_cur = hard;  // the disk "recovers"
        if (::setrlimit(RLIMIT_FSIZE, &rl) != 0) ::_exit(4);
        for (; i < (kFull + kAfter) * kBlock; ++i) w.append(tick(i));
        r[6] = w.close() ? 1 : 0;
        r[7] = w.error().find("File too large") != std::string::npos ? 1 : 0;
        const bool sent = ::write(fds[1], r, sizeof r) == static_cast<ssize_t>(sizeof r);
        ::_exit(sent ? 0 : 5);
    }
    ::close(fds[1]);
    std::uint64_t r[8] = {};
    const ssize_t got = ::read(fds[0], r, sizeof r);
    ::close(fds[0]);
    int status = 0;
    REQUIRE(::waitpid(child, &status, 0) == child);
    REQUIRE(WIFEXITED(status));
    REQUIRE(WEXITSTATUS(status) == 0);
    REQUIRE(got == static_cast<ssize_t>(sizeof r));

    // Up to the limit: 5 whole blocks landed; the 6th came up short against the limit and
    // every later one failed with EFBIG. All were rolled back and counted.
    REQUIRE(r[0] == 5);
    REQUIRE(r[1] == 5 * kBlock);
    REQUIRE(r[2] == kFull - 5);
    REQUIRE(r[3] == (kFull - 5) * kBlock);
    REQUIRE(r[4] == kFull - 5);
    REQUIRE(r[5] == header_bytes(2) + 5 * block_bytes(kBlock));
    REQUIRE(r[6] == 1);  // close() itself had nothing left to fail
    REQUIRE(r[7] == 1);  // the first error says why

    const Contents c = read_back(f.path);
    REQUIRE(c.status.tail == TailState::Clean);
    REQUIRE(c.status.gaps.empty());
    REQUIRE(c.status.blocks == 5 + kAfter);
    std::vector<std::uint64_t> want = range(0, 5 * kBlock), later = range(kFull * kBlock, (kFull + kAfter) * kBlock);
    want.insert(want.end(), later.begin(), later.end());
    REQUIRE(c.ticks == want);
    REQUIRE(std::filesystem::file_size(f.path) == header_bytes(2) + (5 + kAfter) * block_bytes(kBlock));
}

namespace {

// What the tmpfs child saw (it sends this back through a pipe).
struct TmpfsRun {
    int skip_errno = 0;  // not 0: no mount namespace or tmpfs here (the section is skipped)
    std::uint64_t landed = 0, resume = 0, end = 0;  // blocks before the disk filled; tick numbers
    std::uint64_t write_errors = 0, lost_ticks = 0;
    bool file_was_whole = false, enospc = false, resumed = false, closed = false;
};

bool write_proc(const char* file, const std::string& text) {
    std::ofstream f(file);
    f << text;
    f.flush();
    return static_cast<bool>(f);
}

// A mount namespace of our own: as root directly, else inside a user namespace in which
// we are root (where the kernel allows unprivileged ones), so no root is needed.
bool own_mount_namespace() {
    if (::unshare(CLONE_NEWNS) == 0) return true;
    const uid_t uid = ::geteuid();
    const gid_t gid = ::getegid();
    return ::unshare(CLONE_NEWUSER | CLONE_NEWNS) == 0 && write_proc("/proc/self/setgroups", "deny") &&
           write_proc("/proc/self/uid_map", "0 " + std::to_string(uid) + " 1") &&
           write_proc("/proc/self/gid_map", "0 " + std::to_string(gid) + " 1");
}

// In a private mount namespace, so the tmpfs goes away with this process whatever happens:
// fills a 256 KiB tmpfs (a ballast file takes part of it), frees it, writes on, and copies
// the recording to `copy` (outside the tmpfs) for the parent to read.
TmpfsRun fill_tmpfs(const char* dir, const std::string& copy) {
    TmpfsRun run;
    if (!own_mount_namespace() || ::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0 ||
        ::mount("none", dir, "tmpfs", 0, "size=256k") != 0) {
        run.skip_errno = errno != 0 ? errno : EPERM;
        return run;
    }
    const std::string ballast = std::string(dir) + "/ballast", path = std::string(dir) + "/rec";
    const std::vector<unsigned char> bytes(96 * 1024, 0xA5);
    suspd::test::write_bytes(ballast, bytes, bytes.size());
    constexpr std::size_t kBlock = 32;  // 5396-byte blocks: the rest of the 256 KiB fills after ~30
    RecordingWriter w(kBlock, 4);
    if (!w.open(path, "{}")) return run;
    std::uint64_t i = 0;
    while (w.write_errors() < 5 && i < 100 * kBlock) w.append(tick(i++));
    run.landed = w.blocks_written();
    run.file_was_whole = std::filesystem::file_size(path) == w.good_offset();
    run.enospc = w.error().find("No space left on device") != std::string::npos;
    std::filesystem::remove(ballast);  // the disk recovers
    run.resume = i;
    run.resumed = true;
    for (std::size_t k = 0; k < 4 * kBlock; ++k) run.resumed = w.append(tick(i++)) && run.resumed;
    run.end = i;
    run.closed = w.close();
    run.write_errors = w.write_errors();
    run.lost_ticks = w.lost_ticks();
    std::filesystem::copy_file(path, copy);
    return run;
}

}  // namespace

TEST_CASE("a real tmpfs that fills up and is freed again", "[recording][disk][tmpfs]") {
    char dir_template[] = "/tmp/suspd-tmpfs-XXXXXX";
    const char* dir = ::mkdtemp(dir_template);
    REQUIRE(dir != nullptr);
    TempFile copy("tmpfs-copy");
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
        ::close(fds[0]);
        const TmpfsRun run = fill_tmpfs(dir, copy.path);
        const bool sent = ::write(fds[1], &run, sizeof run) == static_cast<ssize_t>(sizeof run);
        ::_exit(sent ? 0 : 1);
    }
    ::close(fds[1]);
    TmpfsRun run;
    const ssize_t got = ::read(fds[0], &run, sizeof run);
    ::close(fds[0]);
    int status = 0;
    REQUIRE(::waitpid(child, &status, 0) == child);
    ::rmdir(dir);
    REQUIRE(WIFEXITED(status));
    REQUIRE(WEXITSTATUS(status) == 0);
    REQUIRE(got == static_cast<ssize_t>(sizeof run));
    if (run.skip_errno != 0) {
        WARN("skipped: cannot mount a tmpfs here (" << std::strerror(run.skip_errno) << ")");
        return;
    }
    constexpr std::uint64_t kBlock = 32;
    REQUIRE(run.landed >= 5);
    REQUIRE(run.file_was_whole);  // at the moment the disk was full: complete blocks only
    REQUIRE(run.enospc);
    REQUIRE(run.resumed);
    REQUIRE(run.closed);
    REQUIRE(run.write_errors == 5);
    REQUIRE(run.lost_ticks == 5 * kBlock);

    const Contents c = read_back(copy.path);
    REQUIRE(c.status.tail == TailState::Clean);
    REQUIRE(c.status.gaps.empty());
    REQUIRE(c.status.blocks == run.landed + 4);
    std::vector<std::uint64_t> want = range(0, run.landed * kBlock), later = range(run.resume, run.end);
    want.insert(want.end(), later.begin(), later.end());
    REQUIRE(c.ticks == want);
}

TEST_CASE("a partial block mid-file (an older writer's disk-full leftover) costs only itself",
          "[recording][resync]") {
    TempFile full("full"), cut("partial");
    {
        RecordingWriter w(4, 4);
        REQUIRE(w.open(full.path, "{}"));
        for (std::uint64_t i = 0; i < 16; ++i) REQUIRE(w.append(tick(i)));  // 4 blocks
        REQUIRE(w.close());
    }
    const auto bytes = suspd::test::read_bytes(full.path);
    const std::size_t b2 = header_bytes(2) + 2 * block_bytes(4), b3 = b2 + block_bytes(4);
    for (std::size_t keep = 1; keep < block_bytes(4); ++keep) {  // the first `keep` bytes of block 2
        std::vector<unsigned char> damaged(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(b2 + keep));
        damaged.insert(damaged.end(), bytes.begin() + static_cast<std::ptrdiff_t>(b3), bytes.end());
        suspd::test::write_bytes(cut.path, damaged, damaged.size());
        INFO("kept " << keep << " bytes of block 2");
        const Contents c = read_back(cut.path);
        REQUIRE(c.status.tail == TailState::Clean);
        REQUIRE(c.status.blocks == 3);
        REQUIRE(c.status.gaps.size() == 1);
        REQUIRE(c.status.gaps[0].offset == b2);
        REQUIRE(c.status.gaps[0].bytes == keep);
        std::vector<std::uint64_t> want = range(0, 8), later = range(12, 16);
        want.insert(want.end(), later.begin(), later.end());
        REQUIRE(c.ticks == want);
    }
}
