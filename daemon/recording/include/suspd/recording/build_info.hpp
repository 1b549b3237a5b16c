// What built this binary: the project version and a build id, for recording headers.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace suspd::daemon {

// The project version (CMake's PROJECT_VERSION), e.g. "0.1.0".
std::string build_version();
// {"git": `git describe --always --dirty` at configure time ("unknown" outside a git
//  checkout), "compiler": e.g. "GNU 12.2.0", "build_type": e.g. "Release"}.
nlohmann::json build_json();

}  // namespace suspd::daemon
