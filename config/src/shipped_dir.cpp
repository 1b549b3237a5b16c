#include "shipped_dir.hpp"

#include <algorithm>
#include <cstdlib>

#include "reader.hpp"

namespace suspd::config::detail {

namespace fs = std::filesystem;

namespace {
// The installed copy: PREFIX/share/suspd beside PREFIX/bin/suspd, wherever the binary was
// installed (a package uses /usr whatever CMAKE_INSTALL_PREFIX the build was configured with),
// else the configured prefix's.
fs::path installed_dir(const std::string& sub) {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const fs::path beside = exe.parent_path().parent_path() / "share" / "suspd";
        if (path_exists(beside / sub)) return beside;
    }
    return SUSPD_INSTALLED_CONFIG_DIR;
}
}  // namespace

fs::path shipped_dir(const std::string& sub) {
    if (const char* env = std::getenv("SUSPD_CONFIG_DIR"); env != nullptr && *env != '\0')
        return fs::path(env) / sub;
    const fs::path built = fs::path(SUSPD_CONFIG_DIR) / sub;
    if (path_exists(built)) return built;
    return installed_dir(sub) / sub;
}

}  // namespace suspd::config::detail

namespace suspd::config {

namespace fs = std::filesystem;

std::string shipped_config_file(const std::string& name) {
    if (const char* env = std::getenv("SUSPD_CONFIG_DIR"); env != nullptr && *env != '\0')
        return (fs::path(env) / name).string();
    const fs::path built = fs::path(SUSPD_CONFIG_DIR) / name;
    if (detail::path_exists(built)) return built.string();
    return (fs::path(SUSPD_INSTALLED_ETC_DIR) / name).string();
}

}  // namespace suspd::config

namespace suspd::config::detail {

std::vector<std::string> shipped_names(const std::string& sub) {
    std::vector<std::string> out;
    std::error_code ec;
    for (fs::directory_iterator it(shipped_dir(sub), ec), end; !ec && it != end; it.increment(ec))
        if (it->path().extension() == ".yaml") out.push_back(it->path().stem().string());
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace suspd::config::detail
