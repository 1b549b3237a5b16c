// The build's identity, passed in by daemon/CMakeLists.txt as definitions on this file only
// (a new commit then recompiles one file, after a re-configure). Other builds of these
// sources (the ThreadSanitizer archive) get "unknown".
#include "suspd/recording/build_info.hpp"

#ifndef SUSPD_VERSION
#define SUSPD_VERSION "unknown"
#endif
#ifndef SUSPD_GIT_DESCRIBE
#define SUSPD_GIT_DESCRIBE "unknown"
#endif
#ifndef SUSPD_COMPILER
#define SUSPD_COMPILER "unknown"
#endif
#ifndef SUSPD_BUILD_TYPE
#define SUSPD_BUILD_TYPE "unknown"
#endif

namespace suspd::daemon {

std::string build_version() { return SUSPD_VERSION; }

nlohmann::json build_json() {
    return {{"git", SUSPD_GIT_DESCRIBE}, {"compiler", SUSPD_COMPILER}, {"build_type", SUSPD_BUILD_TYPE}};
}

}  // namespace suspd::daemon
