// A daemon config and the files it `extends:`, merged into one tree, and that tree as text.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "reader.hpp"

namespace suspd::config::detail {

// The longest chain of `extends:` a config may build (a extends b extends ... : 8 steps).
inline constexpr std::size_t kMaxExtends = 8;

struct ConfigTree {
    YAML::Node root;                   // the merged tree; every node keeps its own file's marks
    std::vector<std::string> files;    // the extending file first, then what it extends
    std::shared_ptr<Origins> origins;  // which file each part of `root` came from
};

// Loads `path` and, through `extends: FILE` (relative to the file that says it), what it
// builds on: mappings merge key by key, the extending file's keys win, anything else
// (sequences, scalars) is replaced whole. A cycle or more than kMaxExtends steps is a
// ConfigError at the `extends:` that closes it.
ConfigTree load_config_tree(const std::string& path);

// The tree as YAML text (block style), e.g. the effective config a recording keeps.
std::string emit_yaml(const YAML::Node& root);

}  // namespace suspd::config::detail
