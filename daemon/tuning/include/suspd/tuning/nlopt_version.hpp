// The NLopt version linked in ("2.7.1"), for the comment headers of plant and gain files.
#pragma once
#include <string>

namespace suspd::tuning {
std::string nlopt_version();
}
