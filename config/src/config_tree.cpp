#include "config_tree.hpp"

#include <algorithm>
#include <filesystem>

namespace suspd::config::detail {

namespace fs = std::filesystem;

namespace {

// One spelling per file for the cycle check: the canonical path where it can be had.
std::string identity(const std::string& path) {
    std::error_code ec;
    const fs::path c = fs::weakly_canonical(fs::path(path), ec);
    return ec ? fs::path(path).lexically_normal().string() : c.string();
}

// Lays `over` (the mapping at dotted `path` of `file`) onto the mapping `base`, in place:
// both mappings merge, anything else of `over` replaces base's whole. The extending file's
// own key and value nodes go in, so their marks (line:col in `file`) stay true.
void overlay(YAML::Node base, const YAML::Node& over, const std::string& path, const std::string& file,
             Origins& origins, int depth) {
    if (depth > kMaxNesting)
        throw ConfigError(file + ": " + (path.empty() ? std::string("top level") : path) + ": nested deeper than " +
                          std::to_string(kMaxNesting) + " levels (or an alias that contains itself)");
    for (const auto& kv : over) {
        const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string();
        const std::string at = path.empty() ? key : path + "." + key;
        const YAML::Node& lookup = base;  // const: a lookup must not insert the key
        YAML::Node existing = lookup[key];
        if (existing && existing.IsMap() && kv.second.IsMap()) {
            overlay(existing, kv.second, at, file, origins, depth + 1);
            continue;
        }
        if (existing) base.remove(key);
        base[kv.first] = kv.second;
        origins.record(at, file);
    }
}

std::string chain_text(const std::vector<std::string>& files, const std::string& next) {
    std::string s;
    for (const auto& f : files) s += f + " -> ";
    return s + next;
}

// Loads `path` (reached through the `extends:` at `from`, "" for the first file) and what
// it extends; returns the merged tree of this level.
YAML::Node load_level(const std::string& path, const std::string& from, ConfigTree& t,
                      std::vector<std::string>& ids) {
    YAML::Node root;
    try {
        root = load_file(path);
    } catch (const ConfigError& e) {
        if (from.empty()) throw;
        throw ConfigError(from + ": " + e.what());  // which extends: led here, and why it failed
    }
    t.files.push_back(path);
    ids.push_back(identity(path));
    if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    Reader top(root, path, "");  // the top level must be a mapping: file:line:col otherwise
    const YAML::Node& lookup = root;
    const YAML::Node ext = lookup["extends"];
    if (!ext) {
        t.origins->fallback = path;  // the root every later file is laid onto
        return root;
    }
    if (!ext.IsScalar() || ext.Scalar().empty()) top.fail("extends", "expected the name of a daemon config file");
    fs::path base(ext.Scalar());
    if (base.is_relative()) base = fs::path(path).parent_path() / base;
    const std::string base_file = base.string();
    if (std::find(ids.begin(), ids.end(), identity(base_file)) != ids.end())
        top.fail("extends", "a cycle: " + chain_text(t.files, base_file));
    if (t.files.size() > kMaxExtends)
        top.fail("extends", "more than " + std::to_string(kMaxExtends) + " levels of extends: " +
                                chain_text(t.files, base_file));
    YAML::Node merged = load_level(base_file, top.where("extends"), t, ids);
    root.remove("extends");
    overlay(merged, root, "", path, *t.origins, 0);
    return merged;
}

}  // namespace

ConfigTree load_config_tree(const std::string& path) {
    ConfigTree t;
    t.origins = std::make_shared<Origins>();
    t.origins->fallback = path;
    std::vector<std::string> ids;
    t.root = load_level(path, "", t, ids);
    return t;
}

std::string emit_yaml(const YAML::Node& root) {
    YAML::Emitter out;
    out << root;
    return std::string(out.c_str()) + "\n";
}

}  // namespace suspd::config::detail
