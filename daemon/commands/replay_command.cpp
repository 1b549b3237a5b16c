// `suspd replay REC`: hardware-in-the-loop replay, flat out. Exit status: 0 replayed (the
// outputs identical or not: the report says), 1 the recording is damaged (replayed as far
// as it reads), 2 bad input (not a recording, a bad option, a header replay cannot use).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "suspd/config/error.hpp"
#include "suspd/drivers/daq.hpp"
#include "suspd/offline/replay.hpp"

namespace suspd::daemon {

void add_replay_command(CLI::App& app, ReplayArgs& a) {
    CLI::App* s = app.add_subcommand(
        "replay",
        "Feed a recording's raw inputs through the pipeline again, flat out, and compare every valve output "
        "with the recorded one (bit-identical with the recording's own config, gains and build)");
    s->add_option("file", a.file, "The recording")->required();
    s->add_option("--config", a.config, "Replay with this daemon config instead of the recorded one");
    s->add_option("--gains", a.gains, "Replay with this gain file (recorded gain changes are then not replayed)");
    s->add_option("--set", a.sets, "Override one value: KEY=VALUE (e.g. gains.lambda=15)");
    s->add_option("--controller", a.controller, "Use this controller wherever one was selected and armed")
        ->check(CLI::IsMember({"passive", "smc", "smc-ndob"}));
    s->add_flag("--json", a.json, "Print one JSON object (keys: README, Replay)");
    s->add_option("--record", a.record, "Write the replayed ticks to FILE (a recording, replaced if it exists)");
}

int run_replay_command(const ReplayArgs& a) {
    ReplayOptions opt;
    ReplayResult r;
    try {
        for (const auto& s : a.sets) opt.sets.push_back(config::parse_override(s));
        opt.config_file = a.config;
        opt.gains_file = a.gains;
        opt.controller = a.controller;
        opt.record = a.record;
        r = replay_recording(a.file, opt);
    } catch (const config::ConfigError& e) {
        std::fprintf(stderr, "suspd replay: %s\n", e.what());
        return kExitBadInput;
    } catch (const drivers::DaqError& e) {
        std::fprintf(stderr, "suspd replay: %s\n", e.what());
        return kExitBadInput;
    } catch (const std::runtime_error& e) {
        std::fprintf(stderr, "suspd replay: %s: %s\n", a.file.c_str(), e.what());
        return kExitBadInput;
    }
    if (a.json)
        std::cout << replay_json(r).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    else
        std::cout << replay_text(r);
    for (const std::string& w : r.warnings) std::fprintf(stderr, "suspd replay: warning: %s\n", w.c_str());
    return r.damaged ? kExitRecordingDamaged : kExitOk;
}

}  // namespace suspd::daemon
