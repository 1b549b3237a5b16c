// `suspd export REC --csv FILE | --mat FILE [--events FILE]`: a recording as CSV (one row
// per tick, units in the column names) and/or as a MATLAB MAT v5 file (one struct `rec`),
// its events as CSV. Formats: docs/recording.md, "Exports".
//
// Outputs are written to FILE.tmp-XXXXXX beside FILE and renamed over FILE only once
// complete; on any failure (or SIGINT/SIGTERM/SIGHUP/SIGPIPE) the temporary file is removed, so
// FILE is either its old self or the whole export. Exit status as `recording info`: 0 the
// recording is intact, 1 damaged but readable (what it holds is exported; the warning
// names the tail and gaps), 2 bad input (not a recording, bad arguments, an output that
// cannot be written).
#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <new>
#include <ostream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "suspd/recording/mat_export.hpp"
#include "suspd/recording/recording.hpp"

namespace suspd::daemon {

namespace {

// An ostream's buffer over a file descriptor that keeps the first write error's errno
// (an ofstream would not say why it failed). Whole buffers go out with write(2).
class FdBuf : public std::streambuf {
public:
    explicit FdBuf(int fd) : fd_(fd), buf_(1u << 20) { setp(buf_.data(), buf_.data() + buf_.size()); }
    int error() const noexcept { return err_; }
    bool flush_all() { return drain(); }

protected:
    int_type overflow(int_type c) override {
        if (!drain()) return traits_type::eof();
        if (!traits_type::eq_int_type(c, traits_type::eof())) {
            *pptr() = traits_type::to_char_type(c);
            pbump(1);
        }
        return traits_type::not_eof(c);
    }
    std::streamsize xsputn(const char* s, std::streamsize n) override {
        const auto room = static_cast<std::streamsize>(epptr() - pptr());
        if (n <= room) {
            std::memcpy(pptr(), s, static_cast<std::size_t>(n));
            pbump(static_cast<int>(n));
            return n;
        }
        if (!drain()) return 0;
        if (n < static_cast<std::streamsize>(buf_.size())) return xsputn(s, n);
        return put(s, static_cast<std::size_t>(n)) ? n : 0;
    }
    int sync() override { return drain() ? 0 : -1; }

private:
    bool drain() {
        const std::size_t n = static_cast<std::size_t>(pptr() - pbase());
        setp(buf_.data(), buf_.data() + buf_.size());
        return put(buf_.data(), n);
    }
    bool put(const char* p, std::size_t n) {
        if (err_) return false;
        while (n > 0) {
            const ssize_t w = ::write(fd_, p, n);
            if (w < 0) {
                if (errno == EINTR) continue;
                err_ = errno;
                return false;
            }
            p += w;
            n -= static_cast<std::size_t>(w);
        }
        return true;
    }

    int fd_;
    std::vector<char> buf_;
    int err_ = 0;
};

// The temporary files still to be removed should a signal end the export (empty: free).
constexpr std::size_t kMaxTemps = 3;
std::array<std::array<char, 4096>, kMaxTemps> g_temps{};

extern "C" void remove_temps_and_die(int sig) {
    for (const auto& t : g_temps)
        if (t[0]) ::unlink(t.data());
    std::signal(sig, SIG_DFL);
    std::raise(sig);
}

// One output: "-" (stdout) or FILE through FILE.tmp-XXXXXX.
struct Output {
    explicit Output(std::string n) : name(std::move(n)) {}
    std::string name;  // as given
    std::string temp;  // empty for stdout
    int fd = -1;
    std::size_t slot = kMaxTemps;

    bool stdout_() const { return name == "-"; }

    // Creates the temporary file (or takes stdout). False with `error`.
    bool open(std::string& error) {
        if (stdout_()) {
            fd = STDOUT_FILENO;
            return true;
        }
        std::random_device rd;
        static const char kAlnum[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
        for (int attempt = 0; attempt < 100; ++attempt) {
            std::string t = name + ".tmp-";
            for (int i = 0; i < 6; ++i) t.push_back(kAlnum[rd() % (sizeof kAlnum - 1)]);
            fd = ::open(t.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
            if (fd >= 0) {
                temp = t;
                for (std::size_t k = 0; k < kMaxTemps && t.size() < g_temps[k].size(); ++k)
                    if (!g_temps[k][0]) {
                        slot = k;
                        std::memcpy(g_temps[k].data(), t.c_str(), t.size() + 1);
                        break;
                    }
                return true;
            }
            if (errno != EEXIST) break;
        }
        error = "cannot write " + name + ": " + std::strerror(errno);
        return false;
    }
    // Closes the descriptor (not stdout's); false with `error` if close failed.
    bool close(std::string& error) {
        if (fd < 0 || stdout_()) return true;
        const int rc = ::close(fd);
        fd = -1;
        if (rc != 0) {
            error = "cannot write " + name + ": " + std::strerror(errno);
            return false;
        }
        return true;
    }
    // Moves the finished temporary file to its name.
    bool commit(std::string& error) {
        if (stdout_()) return true;
        if (::rename(temp.c_str(), name.c_str()) != 0) {
            error = "cannot write " + name + ": " + std::strerror(errno);
            return false;
        }
        forget();
        return true;
    }
    void discard() {
        if (fd >= 0 && !stdout_()) ::close(fd);
        fd = -1;
        if (!temp.empty()) ::unlink(temp.c_str());
        forget();
    }
    void forget() {
        temp.clear();
        if (slot < kMaxTemps) g_temps[slot][0] = '\0';
        slot = kMaxTemps;
    }
};

bool same_file(const struct stat& a, const std::string& path) {
    struct stat b {};
    return ::stat(path.c_str(), &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

int fail(const std::string& what) {
    std::fprintf(stderr, "suspd export: %s\n", what.c_str());
    return kExitBadInput;
}

// Writes the ticks CSV (and, with `events`, the events CSV) from `reader`. False with
// `error` naming the output that could not be written.
bool flushed(std::ostream& os, FdBuf& buf, const Output& o, std::string& error) {
    os.flush();
    if (buf.flush_all() && !buf.error()) return true;
    error = "cannot write " + o.name + ": " + std::strerror(buf.error() ? buf.error() : EIO);
    return false;
}

bool write_csv(RecordingReader& reader, const Output& csv, const Output* events, std::string& error) {
    FdBuf cbuf(csv.fd), ebuf(events ? events->fd : -1);
    std::ostream cout_(&cbuf), eout(&ebuf);
    export_csv(reader, cout_, events ? &eout : nullptr);
    return flushed(cout_, cbuf, csv, error) && (!events || flushed(eout, ebuf, *events, error));
}

}  // namespace

void add_export_command(CLI::App& app, ExportArgs& a) {
    CLI::App* s = app.add_subcommand(
        "export",
        "Export a recording's ticks as CSV (units in the column names) or as a MATLAB MAT v5 file (struct rec), "
        "its events as CSV. Exit status: 0 intact, 1 damaged but readable (what it holds is exported, the damage "
        "is reported), 2 not a recording, bad arguments or an output that cannot be written");
    s->add_option("file", a.file, "The recording")->required()->type_name("REC");
    s->add_option("--csv", a.csv, "Write the ticks as CSV to FILE ('-': standard output)")->type_name("FILE");
    s->add_option("--mat", a.mat, "Write the ticks and events as a MAT v5 file (scipy.io.loadmat, MATLAB load)")
        ->type_name("FILE");
    s->add_option("--events", a.events, "Write the events as CSV (tick,t[s],kind,text) to FILE ('-': standard output)")
        ->type_name("FILE");
}

int run_export_command(const ExportArgs& a) {
    if (a.csv.empty() && a.mat.empty())
        return fail("nothing to export: give --csv FILE and/or --mat FILE (see suspd export --help)");
    if (a.mat == "-") return fail("--mat needs a file name (a MAT file cannot go to standard output)");
    if (a.csv == "-" && a.events == "-") return fail("--csv and --events cannot both be standard output");
    const std::vector<std::string> named = [&] {
        std::vector<std::string> v;
        for (const std::string* s : {&a.csv, &a.mat, &a.events})
            if (!s->empty() && *s != "-") v.push_back(*s);
        return v;
    }();
    for (std::size_t i = 0; i < named.size(); ++i)
        for (std::size_t k = i + 1; k < named.size(); ++k)
            if (named[i] == named[k]) return fail("two outputs named " + named[i]);

    RecordingReader reader;
    if (!reader.open(a.file)) return fail(reader.error());
    struct stat in {};
    if (::stat(a.file.c_str(), &in) != 0) return fail(a.file + ": " + std::strerror(errno));
    for (const std::string& f : named) {
        if (same_file(in, f)) return fail(f + " is the recording itself: not overwritten");
        // Refused before anything is written: with several outputs, a rename failing
        // after another succeeded would leave a partial export.
        struct stat o {};
        if (::stat(f.c_str(), &o) == 0 && S_ISDIR(o.st_mode)) return fail("cannot write " + f + ": " + std::strerror(EISDIR));
    }

    Output csv(a.csv), mat(a.mat), events(a.events);
    std::vector<Output*> outs;
    for (Output* o : {&csv, &mat, &events})
        if (!o->name.empty()) outs.push_back(o);
    for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) std::signal(sig, remove_temps_and_die);
    auto abandon = [&](const std::string& why) {
        for (Output* o : outs) o->discard();
        return fail(why);
    };
    std::string error;
    for (Output* o : outs)
        if (!o->open(error)) return abandon(error);

    std::uint64_t ticks = 0;
    ReadStatus status;
    try {
        if (!a.mat.empty()) {
            MatExportOptions opt;
            opt.reserve_ticks = static_cast<std::uint64_t>(in.st_size) / reader.file_tick_bytes();
            MatExportResult res;
            ::close(mat.fd);  // matio opens the temporary file by its name
            mat.fd = -1;
            if (!export_mat(reader, mat.temp, res, opt)) return abandon("cannot write " + a.mat + ": " + res.error);
            ticks = res.ticks;
            status = reader.status();
            if (!a.events.empty()) {
                FdBuf ebuf(events.fd);
                std::ostream eout(&ebuf);
                write_events_csv(eout, res.events);
                if (!flushed(eout, ebuf, events, error)) return abandon(error);
            }
        }
        if (!a.csv.empty()) {
            // With --mat too, the CSV reads the file again (the MAT export consumed the reader).
            RecordingReader again;
            RecordingReader* r = &reader;
            if (!a.mat.empty()) {
                if (!again.open(a.file)) return abandon(again.error());
                r = &again;
            }
            if (!write_csv(*r, csv, a.mat.empty() && !a.events.empty() ? &events : nullptr, error)) return abandon(error);
            if (a.mat.empty()) {
                ticks = r->status().ticks;
                status = r->status();
            }
        }
    } catch (const std::bad_alloc&) {
        return abandon("out of memory");
    }
    for (Output* o : outs)
        if (!o->close(error)) return abandon(error);
    for (Output* o : outs)
        if (!o->commit(error)) return abandon(error);

    if (status.tail == TailState::Clean && status.gaps.empty()) return kExitOk;
    std::string warn = "suspd export: warning: " + a.file + " is damaged: tail " + to_string(status.tail);
    if (status.tail != TailState::Clean) warn += " (" + status.message + ")";
    if (!status.gaps.empty())
        warn += ", " + std::to_string(status.gaps.size()) + " damaged region(s) skipped (" +
                std::to_string(status.gap_bytes) + " bytes, the first at offset " +
                std::to_string(status.gaps.front().offset) + ": " + status.gaps.front().reason + ")";
    warn += "; exported the " + std::to_string(ticks) + " ticks and " + std::to_string(status.events) +
            " events it holds\n";
    std::fputs(warn.c_str(), stderr);
    return kExitRecordingDamaged;
}

}  // namespace suspd::daemon
