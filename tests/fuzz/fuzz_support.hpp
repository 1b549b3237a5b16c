// What every fuzz target shares: a ConfigError is the loaders' answer to bad input; any
// other exception escaping them is a finding (as are crashes and sanitizer reports).
#pragma once
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <typeinfo>

#include "suspd/config/error.hpp"

namespace suspd_fuzz {

template <class F>
void expect_only_config_errors(const char* what, F&& f) {
    try {
        f();
    } catch (const suspd::config::ConfigError&) {
        // the documented answer to bad input
    } catch (const std::exception& e) {
        std::fprintf(stderr, "FINDING: %s threw %s: %s\n", what, typeid(e).name(), e.what());
        std::abort();
    } catch (...) {
        std::fprintf(stderr, "FINDING: %s threw a non-std exception\n", what);
        std::abort();
    }
}

}  // namespace suspd_fuzz
