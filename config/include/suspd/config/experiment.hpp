// An experiment file (config/experiments/*.yaml): the bench routine of the paper's Section 5
// as data. The road profile the servo plays, the controllers in order, how long each is
// measured, the settle time at rest between them, and how often the sequence repeats.
#pragma once
#include <string>
#include <vector>

#include "suspd/config/error.hpp"
#include "suspd/config/scenario.hpp"
#include "suspd/control/types.hpp"

namespace suspd::config {

struct ExperimentSpec {
    std::string name;                 // `name:`, else the file's stem
    std::string file;                 // where it was loaded from
    std::string text;                 // the file as loaded, with --set applied (for the recording header)
    RoadSpec road{};                  // `road:` (the scenario schema): m from the plate's rest position
    std::string road_label;           // a one-word description for the marks ("sine", "bump", ...)
    std::vector<control::ControllerKind> controllers{control::ControllerKind::Passive,
                                                     control::ControllerKind::Smc,
                                                     control::ControllerKind::SmcNdob};
    double duration_s = 15.0;         // `duration:` s, the measured window of each segment
    double settle_s = 5.0;            // `settle:` s, armed at rest before each segment's road starts
    double ramp_s = -1.0;             // `ramp:` s, blend in/out; < 0: the channel map's road_servo.ramp_s
    int repetitions = 1;              // `repetitions:` the controller sequence, this many times
    std::string gains_file;           // `gains_file:` (relative to the file); empty: the daemon's gains
};

// NAME (config/experiments/NAME.yaml) or a path to a file.
std::string resolve_experiment(const std::string& name_or_file);
// The names of the experiments shipped in config/experiments/.
std::vector<std::string> experiment_names();
// Throws ConfigError with file:line:col, key and allowed range (unknown keys are errors).
ExperimentSpec load_experiment(const std::string& name_or_file, const std::vector<Override>& sets = {});

}  // namespace suspd::config
