// libFuzzer target: bytes as "key=value" lines (--set, or a socket `gains set`), applied to
// the gains in force, to config/sim.yaml (which extends bench.yaml), to the paper-bump
// scenario and to a gains file.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_support.hpp"
#include "suspd/config/daemon_config.hpp"
#include "suspd/config/scenario.hpp"

namespace {
const std::string kSim = std::string(SUSPD_SOURCE_DIR) + "/config/sim.yaml";
const std::string kGains = std::string(SUSPD_SOURCE_DIR) + "/config/gains/paper.yaml";

std::vector<suspd::config::Override> parse_lines(std::string_view text) {
    std::vector<suspd::config::Override> sets;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t nl = text.find('\n', start);
        const std::string line(text.substr(start, nl == std::string_view::npos ? std::string_view::npos : nl - start));
        try {
            sets.push_back(suspd::config::parse_override(line));
        } catch (const suspd::config::ConfigError&) {
            // A socket request is not parsed by parse_override: an empty key reaches the
            // loaders as it is ({"": "0"}).
            const std::size_t eq = line.find('=');
            if (eq != std::string::npos) sets.push_back({line.substr(0, eq), line.substr(eq + 1)});
        }
        if (nl == std::string_view::npos) break;
        start = nl + 1;
    }
    return sets;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace suspd::config;
    const std::vector<Override> sets = parse_lines(std::string_view(reinterpret_cast<const char*>(data), size));
    suspd_fuzz::expect_only_config_errors("apply_gain_overrides",
                                          [&] { (void)apply_gain_overrides(suspd::control::Gains{}, sets); });
    suspd_fuzz::expect_only_config_errors("load_daemon_config", [&] { (void)load_daemon_config(kSim, sets); });
    suspd_fuzz::expect_only_config_errors("load_scenario", [&] {
        ScenarioOptions o;
        o.sets = sets;
        (void)load_scenario("paper-bump", o);
    });
    suspd_fuzz::expect_only_config_errors("load_gains_file", [&] { (void)load_gains_file(kGains, sets); });
    return 0;
}
