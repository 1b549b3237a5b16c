// Reading configuration files: only regular files, never blocking, errors as ConfigError.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "reader.hpp"

namespace suspd::config::detail {

namespace {
// Far beyond any configuration, and small enough that a mistaken path (a log, an image)
// cannot make a loader eat the memory of the bench PC.
constexpr off_t kMaxFileBytes = 16 << 20;

// Closes on every path out.
class Fd {
public:
    explicit Fd(int fd) : fd_(fd) {}
    Fd(Fd&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
    Fd& operator=(Fd&&) = delete;
    ~Fd() {
        if (fd_ >= 0) ::close(fd_);
    }
    int get() const { return fd_; }

private:
    int fd_;
};

[[noreturn]] void refuse(const std::string& path, const std::string& why) { throw ConfigError(path + ": " + why); }

// Opens `path` for reading if it is a regular file; returns its size. O_NONBLOCK: opening
// a FIFO must not wait for a writer; fstat on the open descriptor then judges the very
// file we would read (no check-then-open race).
Fd open_regular(const std::string& path, off_t& size) {
    Fd f(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC));
    if (f.get() < 0) {
        const int err = errno;
        if (err == ENOENT) refuse(path, "cannot open file");
        refuse(path, std::string("cannot open file: ") + std::strerror(err));
    }
    struct stat st {};
    if (::fstat(f.get(), &st) != 0) refuse(path, std::string("cannot open file: ") + std::strerror(errno));
    if (S_ISDIR(st.st_mode)) refuse(path, "is a directory, not a YAML file");
    if (!S_ISREG(st.st_mode)) refuse(path, "is not a regular file (a FIFO, socket or device)");
    size = st.st_size;
    return f;
}
}  // namespace

void check_regular_file(const std::string& path) {
    off_t size = 0;
    (void)open_regular(path, size);
}

std::string read_regular_file(const std::string& path) {
    off_t size = 0;
    const Fd f = open_regular(path, size);
    if (size > kMaxFileBytes) refuse(path, "is larger than 16 MiB, not a configuration file");
    std::string text;
    char buf[65536];
    for (;;) {
        const ssize_t n = ::read(f.get(), buf, sizeof buf);
        if (n == 0) break;
        if (n < 0) {
            if (errno == EINTR) continue;
            refuse(path, std::string("cannot read file: ") + std::strerror(errno));
        }
        text.append(buf, static_cast<std::size_t>(n));
        // A regular file that grows while we read (or lies about its size, as /proc does).
        if (text.size() > static_cast<std::size_t>(kMaxFileBytes))
            refuse(path, "is larger than 16 MiB, not a configuration file");
    }
    return text;
}

bool path_exists(const std::filesystem::path& p) noexcept {
    std::error_code ec;
    return std::filesystem::exists(p, ec) && !ec;
}

YAML::Node load_file(const std::string& path) {
    const std::string text = read_regular_file(path);
    const auto at = [&](const YAML::Mark& m) {
        return path + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": ";
    };
    try {
        return YAML::Load(text);
    } catch (const YAML::DeepRecursion& e) {
        // yaml-cpp's own depth guard keeps its recursive parser off the end of the stack.
        throw ConfigError(at(e.mark) + "YAML nested too deeply (depth " + std::to_string(e.depth()) + ")");
    } catch (const YAML::ParserException& e) {
        throw ConfigError(at(e.mark) + "YAML syntax error: " + e.msg);
    }
}

}  // namespace suspd::config::detail
