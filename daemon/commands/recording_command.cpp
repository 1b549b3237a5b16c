// `suspd recording info REC [--json]`: a recording's header summary, ticks, duration,
// events, tail and gaps. Any file may be given: none ends the process.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "suspd/recording/recording_info.hpp"

namespace suspd::daemon {

void add_recording_command(CLI::App& app, RecordingArgs& a) {
    CLI::App* r = app.add_subcommand("recording", "Inspect recordings");
    r->require_subcommand(1);
    CLI::App* info = r->add_subcommand(
        "info",
        "Header, ticks, duration, events, tail state and gaps of a recording. Exit status: 0 intact, "
        "1 damaged but readable (torn, corrupt or skipped blocks, missing ticks; reported as far as it reads), "
        "2 not a recording (the reason is printed)");
    info->add_option("file", a.file, "The recording")->required();
    info->add_flag("--json", a.json, "Print one JSON object (keys: docs/recording.md)");
}

int run_recording_command(const CLI::App& app, const RecordingArgs& a) {
    const CLI::App* r = app.get_subcommand("recording");
    if (!r->got_subcommand("info")) return kExitBadInput;
    const RecordingInfo info = summarize_recording(a.file);
    if (a.json) {
        // replace: event texts and header strings are the file's bytes, not always UTF-8.
        std::cout << info_json(info).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    } else if (info.recording) {
        std::cout << info_text(info);
    }
    if (!info.recording) {
        std::fprintf(stderr, "suspd recording info: %s\n", info.error.c_str());
        return kExitBadInput;
    }
    return info.intact() ? kExitOk : kExitRecordingDamaged;
}

}  // namespace suspd::daemon
