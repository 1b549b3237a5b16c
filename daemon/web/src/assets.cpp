#include "suspd/web/assets.hpp"

#include <fstream>
#include <sstream>

namespace suspd::web {

std::optional<AssetBody> find_asset(std::string_view path, const std::string& dir) {
    for (const Asset& a : embedded_assets()) {
        if (path != a.path) continue;
        // Only names from the table reach the file system: no path of the request does.
        const bool vendor = std::string_view(a.path).rfind("/vendor/", 0) == 0;
        if (!dir.empty() && !vendor) {
            std::ifstream in(dir + "/" + a.file, std::ios::binary);
            if (!in) return std::nullopt;
            std::ostringstream s;
            s << in.rdbuf();
            return AssetBody{a.content_type, s.str()};
        }
        return AssetBody{a.content_type, std::string(reinterpret_cast<const char*>(a.data), a.size)};
    }
    return std::nullopt;
}

}  // namespace suspd::web
