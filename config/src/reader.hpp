// The schema engine behind every loader: reads typed, bounded values out of a YAML
// mapping, remembers which keys were consumed, and reports file:line:column errors.
#pragma once
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "suspd/config/error.hpp"

namespace suspd::config::detail {

// Bounds of a number: [min, max], open when the *_open flag is set.
struct Range {
    double min = -1e300, max = 1e300;
    bool min_open = false, max_open = false;
    static Range at_least(double m) { return {m, 1e300, false, false}; }
    static Range above(double m) { return {m, 1e300, true, false}; }
    static Range closed(double a, double b) { return {a, b, false, false}; }
    static Range any() { return {}; }
    std::string describe() const;
    bool contains(double v) const;
};

class Reader {
public:
    // `path` is the dotted key prefix of this mapping ("" at the top), `file` where it came from.
    Reader(YAML::Node node, std::string file, std::string path);

    double number(const std::string& key, double def, Range r, const char* unit);
    long integer(const std::string& key, long def, long min, long max);
    bool boolean(const std::string& key, bool def);
    std::string string(const std::string& key, const std::string& def);
    // One of `allowed`; the message lists them.
    std::string choice(const std::string& key, const std::string& def,
                       std::initializer_list<const char*> allowed);
    bool has(const std::string& key) const;
    // A nested mapping (absent: an empty one). `file` overrides where it came from.
    Reader section(const std::string& key, std::optional<std::string> file = std::nullopt);
    // A sequence of mappings.
    std::vector<Reader> list(const std::string& key);
    std::vector<std::string> words(const std::string& key, const std::vector<std::string>& def);

    // Every key present but never read is an error ("did you mean ...?").
    void finish() const;

    [[noreturn]] void fail(const std::string& key, const std::string& what) const;
    std::string where(const std::string& key) const;  // "file:line:col: path.key"
    const std::string& file() const { return file_; }
    const YAML::Node& node() const { return node_; }

private:
    YAML::Node child(const std::string& key);
    std::string full(const std::string& key) const;
    std::string location(const YAML::Node& n) const;

    YAML::Node node_;
    std::string file_, path_;
    std::set<std::string> used_;
    std::vector<std::string> known_;
};

// Loads a YAML file; a parse error becomes a ConfigError with file:line:col.
YAML::Node load_file(const std::string& path);
// Applies --set overrides onto a tree (creating maps as needed).
void apply_overrides(YAML::Node& root, const std::vector<Override>& sets);

}  // namespace suspd::config::detail
