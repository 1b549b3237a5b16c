// Small helpers shared by the config tests: temporary files and the text of a ConfigError.
#pragma once
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "suspd/config/error.hpp"

namespace suspd_test {

// A fresh file `name` under the system temp dir's `dir`, holding `text`.
inline std::string write_file(const std::string& dir, const std::string& name, const std::string& text) {
    const auto d = std::filesystem::temp_directory_path() / dir;
    std::filesystem::create_directories(d);
    const auto p = d / name;
    std::ofstream(p) << text;
    return p.string();
}

// What `f` threw as a ConfigError; "(no error)" or "(other exception: ...)" otherwise,
// so a check on the message also proves no other exception type escaped.
inline std::string config_error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const suspd::config::ConfigError& e) {
        return e.what();
    } catch (const std::exception& e) {
        return std::string("(other exception: ") + e.what() + ")";
    }
    return "(no error)";
}

inline std::string source_dir() { return SUSPD_SOURCE_DIR; }

}  // namespace suspd_test
