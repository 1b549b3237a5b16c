#include "suspd/service/recording_path.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <filesystem>
#include <system_error>

namespace suspd::daemon {

namespace fs = std::filesystem;

namespace {

// `p` is `root` or below it; both lexically normal and absolute.
bool within(const fs::path& p, const fs::path& root) {
    const fs::path rel = p.lexically_relative(root);
    return !rel.empty() && *rel.begin() != "..";
}

fs::path normal_dir(const std::string& dir) {
    fs::path root = fs::path(dir).lexically_normal();
    if (root.has_relative_path() && !root.has_filename()) root = root.parent_path();  // "a/b/" -> "a/b"
    return root;
}

}  // namespace

RecordingPath recording_path(const std::string& dir, const std::string& name) {
    const fs::path root = normal_dir(dir);
    const std::string in_dir = " (recordings go in " + root.string() + ")";
    auto refuse = [&](const std::string& why) { return RecordingPath{"", "record start: " + why + in_dir}; };
    auto refuse_outside = [&](const std::string& why) {  // `why` names the directory already
        return RecordingPath{"", "record start: " + why};
    };
    if (name.empty()) return refuse("an empty name; give a file name");
    // A NUL would cut the name short in open(2), past what was checked here.
    for (const char c : name)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return refuse("a name may not contain control characters");
    const fs::path n(name);
    for (const auto& part : n)
        if (part == "..") return refuse("\"" + name + "\": a name may not contain \"..\"");
    const fs::path target = (n.is_absolute() ? n : root / n).lexically_normal();
    if (!target.has_filename()) return refuse("\"" + name + "\" names a directory, not a file");
    if (!within(target.parent_path(), root))
        return refuse_outside("\"" + name + "\" is outside the recording directory " + root.string() +
                              "; give a name relative to it, or an absolute path inside it");

    std::error_code ec;
    const fs::path real_root = fs::canonical(root, ec);
    if (ec) return {"", "record start: the recording directory " + root.string() + " (recording.dir): " + ec.message()};
    if (!fs::is_directory(real_root, ec))
        return {"", "record start: the recording directory " + root.string() + " (recording.dir) is not a directory"};
    // Down from the root, each directory resolved: a symbolic link may not lead out.
    fs::path cur = root;
    for (const auto& part : target.parent_path().lexically_relative(root)) {
        if (part == ".") continue;
        cur /= part;
        if (::mkdir(cur.c_str(), 0750) != 0 && errno != EEXIST)
            return refuse("cannot create " + cur.string() + ": " + std::error_code(errno, std::generic_category()).message());
        const fs::path real = fs::canonical(cur, ec);
        if (ec) return refuse(cur.string() + ": " + ec.message());
        if (!within(real, real_root))
            return refuse_outside("\"" + name + "\": " + cur.string() + " resolves to " + real.string() +
                                  ", outside the recording directory " + root.string());
        if (!fs::is_directory(real, ec)) return refuse("\"" + name + "\": " + cur.string() + " is not a directory");
    }
    return {target.string(), ""};
}

std::string experiment_recording_name(const std::string& experiment, std::time_t when, int attempt) {
    std::string name;
    for (const char c : experiment) {
        const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                           c == '_' || (c == '.' && !name.empty());
        name += plain ? c : '_';
    }
    if (name.empty()) name = "experiment";
    if (name.size() > 128) name.resize(128);  // well inside NAME_MAX with the stamp
    std::tm tm{};
    ::gmtime_r(&when, &tm);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &tm);
    return name + "-" + stamp + (attempt > 1 ? "-" + std::to_string(attempt) : std::string()) + ".rec";
}

}  // namespace suspd::daemon
