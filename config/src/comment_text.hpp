// "# "-prefixed comment lines for the files suspd writes (gain files, plant files).
#pragma once
#include <string>

namespace suspd::config::detail {

// Each line of `text` (split at '\n') as "# line\n" ("#\n" when empty); "" for "".
inline std::string comment_block(const std::string& text) {
    std::string out;
    std::size_t start = 0;
    while (!text.empty()) {
        const std::size_t nl = text.find('\n', start);
        const std::string line = text.substr(start, nl == std::string::npos ? std::string::npos : nl - start);
        out += line.empty() ? "#\n" : "# " + line + "\n";
        if (nl == std::string::npos) break;
        start = nl + 1;
    }
    return out;
}

}  // namespace suspd::config::detail
