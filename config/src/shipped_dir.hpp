// Where the files shipped with suspd (config/scenarios/, config/experiments/) are found.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace suspd::config::detail {

// `sub` ("scenarios", "experiments") of: $SUSPD_CONFIG_DIR (an installed daemon, a user's own
// set), else the source tree this binary was built from, else the installed copy.
std::filesystem::path shipped_dir(const std::string& sub);
// The stems of the .yaml files in shipped_dir(sub), sorted.
std::vector<std::string> shipped_names(const std::string& sub);

}  // namespace suspd::config::detail
