// libFuzzer target: any bytes as a daemon config, a scenario, a gains file, a plant file and
// an experiment. The input is written to a private directory next to links to the shipped
// bench.yaml and gains/, so `extends: bench.yaml` and `gains_file: gains/paper.yaml` resolve
// as in config/ (an experiment's gains_file checks and loads the file it names).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz_support.hpp"
#include "suspd/config/daemon_config.hpp"
#include "suspd/config/experiment.hpp"
#include "suspd/config/plant_file.hpp"
#include "suspd/config/scenario.hpp"

namespace fs = std::filesystem;

namespace {
std::string g_dir;    // this process's workspace, removed at exit
std::string g_input;  // the file every input is written to

void remove_workspace() {
    std::error_code ec;
    fs::remove_all(g_dir, ec);  // the links go, not what they point at
}

void make_workspace() {
    char tmpl[] = "/tmp/suspd-fuzz-config-XXXXXX";
    const char* dir = ::mkdtemp(tmpl);
    if (dir == nullptr) std::abort();
    g_dir = dir;
    std::atexit(remove_workspace);
    const fs::path config = fs::path(SUSPD_SOURCE_DIR) / "config";
    std::error_code ec;
    for (const char* name : {"bench.yaml", "sim.yaml", "gains", "scenarios"})
        fs::create_symlink(config / name, fs::path(dir) / name, ec);
    g_input = (fs::path(dir) / "input.yaml").string();
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    make_workspace();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    {
        std::ofstream out(g_input, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    }
    using namespace suspd::config;
    suspd_fuzz::expect_only_config_errors("load_daemon_config", [] { (void)load_daemon_config(g_input); });
    suspd_fuzz::expect_only_config_errors("load_scenario", [] { (void)load_scenario(g_input); });
    suspd_fuzz::expect_only_config_errors("load_gains_file", [] { (void)load_gains_file(g_input); });
    suspd_fuzz::expect_only_config_errors("load_plant_file", [] { (void)load_plant_file(g_input); });
    suspd_fuzz::expect_only_config_errors("load_experiment", [] { (void)load_experiment(g_input); });
    return 0;
}
