// load_experiment: an experiment file with the scenarios' reader and road schema.
#include "suspd/config/experiment.hpp"

#include <algorithm>
#include <filesystem>

#include "config_tree.hpp"
#include "schema.hpp"
#include "shipped_dir.hpp"

namespace suspd::config {

namespace fs = std::filesystem;
using detail::Range;
using detail::Reader;

std::vector<std::string> experiment_names() { return detail::shipped_names("experiments"); }

std::string resolve_experiment(const std::string& name_or_file) {
    if (name_or_file.find('/') != std::string::npos || fs::path(name_or_file).extension() == ".yaml") {
        if (!detail::path_exists(name_or_file)) throw ConfigError(name_or_file + ": no such experiment file");
        return name_or_file;
    }
    const fs::path p = detail::shipped_dir("experiments") / (name_or_file + ".yaml");
    if (detail::path_exists(p)) return p.string();
    std::string known;
    for (const auto& n : experiment_names()) known += (known.empty() ? "" : ", ") + n;
    throw ConfigError("unknown experiment '" + name_or_file + "'; known: " + known +
                      " (or give a path to a .yaml file)");
}

namespace {

// A path named in `r`'s `key`, relative to the file that names it, made absolute: the
// experiment runs in the daemon, whose working directory is not the user's.
std::string beside(const Reader& r, const std::string& key, const std::string& path) {
    fs::path p(path);
    if (p.is_relative()) p = fs::path(r.file_of(key)).parent_path() / p;
    return fs::absolute(p).lexically_normal().string();
}

void read_road_section(Reader& top, ExperimentSpec& ex) {
    // On the bench the road moves a plate: the profile is never a default.
    if (!top.has("road")) top.fail("road", "an experiment names its road (type: sine | bump | iso8608 | csv)");
    Reader road = top.section("road");
    detail::read_road(road, ex.road, fs::path(ex.file).parent_path().string());
    if (ex.road.type == "csv") {
        ex.road.csv = fs::absolute(ex.road.csv).lexically_normal().string();
        // Refused now, not when its segment starts, maybe an hour into the run.
        try {
            detail::check_regular_file(ex.road.csv);
        } catch (const ConfigError& e) {
            road.fail("file", e.what());
        }
    }
    ex.road_label = ex.road.type;
}

void read_controllers(Reader& top, ExperimentSpec& ex) {
    std::vector<std::string> names;
    for (auto k : ex.controllers) names.emplace_back(control::to_string(k));
    ex.controllers.clear();
    // In order; a controller may appear more than once (passive, smc-ndob, passive).
    for (const auto& n : top.words("controllers", names)) {
        control::ControllerKind k{};
        if (!control::parse_controller_kind(n.c_str(), k))
            top.fail("controllers", "'" + n + "' is not a controller; allowed: passive, smc, smc-ndob");
        ex.controllers.push_back(k);
    }
    if (ex.controllers.empty()) top.fail("controllers", "an experiment needs at least one controller");
}

void read_gains_file(Reader& top, ExperimentSpec& ex) {
    if (!top.has("gains_file")) {
        (void)top.string("gains_file", "");  // known, so `finish` lists it and accepts `gains_file: ~`
        return;
    }
    const std::string g = top.string("gains_file", "");
    if (g.empty()) top.fail("gains_file", "must name a gains file (leave the key out for the daemon's gains)");
    ex.gains_file = beside(top, "gains_file", g);
    if (!detail::path_exists(ex.gains_file)) top.fail("gains_file", "'" + ex.gains_file + "': no such file");
    (void)load_gains_file(ex.gains_file);  // its own file:line errors, now rather than mid-run
}

ExperimentSpec load(const std::string& name_or_file, const std::vector<Override>& sets) {
    ExperimentSpec ex;
    ex.file = resolve_experiment(name_or_file);
    YAML::Node root = detail::load_file(ex.file);
    if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    (void)Reader(root, ex.file, "");  // the top level must be a mapping: file:line:col otherwise
    detail::apply_overrides(root, sets);

    Reader top(root, ex.file, "");
    ex.name = top.string("name", fs::path(ex.file).stem().string());
    if (ex.name.empty()) top.fail("name", "must not be empty (it names the segments' marks)");
    read_road_section(top, ex);
    read_controllers(top, ex);
    ex.duration_s = top.number("duration", ex.duration_s, Range{0, 3600, true, false}, "s");
    ex.settle_s = top.number("settle", ex.settle_s, Range::closed(0, 600), "s");
    const bool ramp_given = top.has("ramp");
    const double ramp = top.number("ramp", 0.0, Range::closed(0, 60), "s");
    ex.ramp_s = ramp_given ? ramp : -1.0;
    ex.repetitions = static_cast<int>(top.integer("repetitions", ex.repetitions, 1, 100));
    read_gains_file(top, ex);
    top.finish();

    // Tabulated over what one segment plays (its window and both ramps when known); beyond
    // the table the road sums its sines, the same values at a higher cost per tick.
    ex.road.iso.table_duration = ex.duration_s + 2.0 * std::max(ex.ramp_s, 0.0) + 1.0;
    // What the recording keeps: the file with --set applied, paths as resolved, since the
    // text no longer sits next to the files it named.
    if (!ex.gains_file.empty()) root["gains_file"] = ex.gains_file;
    if (ex.road.type == "csv") root["road"]["file"] = ex.road.csv;
    ex.text = detail::emit_yaml(root);
    return ex;
}

}  // namespace

ExperimentSpec load_experiment(const std::string& name_or_file, const std::vector<Override>& sets) {
    return detail::guarded_load(name_or_file, [&] { return load(name_or_file, sets); });
}

}  // namespace suspd::config
