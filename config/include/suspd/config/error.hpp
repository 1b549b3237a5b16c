// Configuration errors: one message naming file:line:column, the key, and the allowed range.
#pragma once
#include <stdexcept>
#include <string>

namespace suspd::config {

class ConfigError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// "key=value" overrides from the command line (--set), applied after the files.
struct Override {
    std::string key;    // dotted path, e.g. "gains.lambda"
    std::string value;  // parsed as YAML (a number, a word, [a, b], ...)
};
// Parses "a.b=c"; throws ConfigError naming the argument when it has no '=' or no key.
Override parse_override(const std::string& arg);

}  // namespace suspd::config
