// The optimisation library's version, for the headers of the files identify and tune write.
#include <nlopt.hpp>

#include <string>

#include "suspd/tuning/nlopt_version.hpp"

namespace suspd::tuning {

std::string nlopt_version() {
    int major = 0, minor = 0, bugfix = 0;
    nlopt::version(major, minor, bugfix);
    return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix);
}

}  // namespace suspd::tuning
