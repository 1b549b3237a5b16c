// The schema engine behind every loader: reads typed, bounded values out of a YAML
// mapping, remembers which keys were consumed, and reports file:line:column errors.
#pragma once
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <exception>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <utility>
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

// The deepest nesting any walker of ours follows (override values, `extends:` merges).
// Real configuration is 4 levels deep; this bounds recursion through alias cycles too.
inline constexpr int kMaxNesting = 32;

// Where the parts of a merged tree came from (`extends:`): the longest recorded dotted-path
// prefix names the file, else `fallback` (the file whose root the merge was built on).
struct Origins {
    std::string fallback;
    std::vector<std::pair<std::string, std::string>> paths;  // dotted path -> file
    const std::string& file_of(const std::string& path) const;
    // Records `file` for `path` and forgets what was recorded below it (replaced whole).
    void record(const std::string& path, const std::string& file);
};
// True when `prefix` is `path` or one of its ancestors ("a" of "a.b" and "a[0]").
bool path_within(const std::string& path, const std::string& prefix);

class Reader {
public:
    // `path` is the dotted key prefix of this mapping ("" at the top), `file` where it came
    // from; `origins` (may be null) names the file of each part of a merged tree instead.
    Reader(YAML::Node node, std::string file, std::string path,
           std::shared_ptr<const Origins> origins = nullptr);

    double number(const std::string& key, double def, Range r, const char* unit);
    long integer(const std::string& key, long def, long min, long max);
    bool boolean(const std::string& key, bool def);
    std::string string(const std::string& key, const std::string& def);
    // One of `allowed`; the message lists them.
    std::string choice(const std::string& key, const std::string& def,
                       std::initializer_list<const char*> allowed);
    std::string choice(const std::string& key, const std::string& def, std::span<const char* const> allowed);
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
    // The file `key` of this mapping was written in (differs from file() under `extends:`).
    const std::string& file_of(const std::string& key) const;
    const YAML::Node& node() const { return node_; }

private:
    YAML::Node child(const std::string& key);
    std::string full(const std::string& key) const;
    // "file:line:col: " of `n`, the node at dotted path `path`.
    std::string location(const YAML::Node& n, const std::string& path) const;

    YAML::Node node_;
    std::string file_, path_;
    std::shared_ptr<const Origins> origins_;
    std::set<std::string> used_;
    std::vector<std::string> known_;
};

// The contents of a regular file. Anything else (missing, a directory, a FIFO or device,
// which would block or never end, larger than 16 MiB) is a ConfigError naming `path`.
std::string read_regular_file(const std::string& path);
// The same refusal without reading (a CSV road, read later by sim/).
void check_regular_file(const std::string& path);
// std::filesystem::exists without the throw: a name the kernel refuses (too long, say)
// is simply not there.
bool path_exists(const std::filesystem::path& p) noexcept;
// Loads a YAML file; a parse error becomes a ConfigError with file:line:col.
YAML::Node load_file(const std::string& path);
// Parses `text` (from `what`, e.g. "--set k=v") into a tree without marks, so errors say
// "(--set)"; a syntax error, or nesting deeper than kMaxNesting (alias cycles), is a ConfigError.
YAML::Node parse_value(const std::string& text, const std::string& what);
// Applies --set overrides onto a mapping (creating maps as needed). Keys are dotted paths
// of non-empty components.
void apply_overrides(YAML::Node& root, const std::vector<Override>& sets);

// Runs a whole load: any exception but ConfigError (yaml-cpp's, the standard library's)
// becomes a ConfigError naming `file`, so loaders throw nothing else for any input.
template <class F>
auto guarded_load(const std::string& file, F&& load) -> decltype(load()) {
    try {
        return load();
    } catch (const ConfigError&) {
        throw;
    } catch (const YAML::Exception& e) {
        throw ConfigError(file + ": " + e.what());
    } catch (const std::exception& e) {
        throw ConfigError(file + ": " + e.what());
    }
}

}  // namespace suspd::config::detail
