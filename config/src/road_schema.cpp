#include <filesystem>
#include <string_view>

#include "schema.hpp"

namespace suspd::config::detail {

void read_road(Reader& r, RoadSpec& road, const std::string& base_dir) {
    road.type = r.choice("type", road.type, {"sine", "bump", "iso8608", "csv"});
    if (road.type == "sine") {
        road.sine.amplitude = r.number("amplitude", road.sine.amplitude, Range::at_least(0), "m");
        road.sine.freq = r.number("freq", road.sine.freq, Range::at_least(0), "Hz");
    } else if (road.type == "bump") {
        // Eq. (48) printed at scale 1 is a 0.1 m bump; MODEL.md §3 uses 0.2.
        road.bump.scale = r.number("scale", road.bump.scale, Range::at_least(0), "");
        road.bump.rough = r.boolean("rough", road.bump.rough);
    } else if (road.type == "iso8608") {
        const std::string cls = r.choice("class", std::string(1, road.iso.road_class),
                                         {"A", "B", "C", "D", "E", "F", "G", "H"});
        road.iso.road_class = cls[0];
        road.iso.speed = r.number("speed", road.iso.speed, Range::above(0), "m/s");
        road.iso.seed = static_cast<std::uint64_t>(r.integer("seed", static_cast<long>(road.iso.seed), 0, 1L << 62));
        road.iso.n_min = r.number("n_min", road.iso.n_min, Range::above(0), "cycles/m");
        road.iso.n_max = r.number("n_max", road.iso.n_max, Range::above(0), "cycles/m");
        if (road.iso.n_max <= road.iso.n_min) r.fail("n_max", "must be above n_min");
        road.iso.components = static_cast<int>(r.integer("components", road.iso.components, 1, 100000));
    } else {
        road.csv = r.string("file", road.csv);
        if (road.csv.empty()) r.fail("file", "a csv road needs a file of t,zr rows");
        // Relative to the scenario file, so a scenario and its road travel together.
        std::filesystem::path p(road.csv);
        if (p.is_relative() && !base_dir.empty() && !path_exists(p))
            road.csv = (std::filesystem::path(base_dir) / p).string();
    }
    r.finish();
}

namespace {
// The kinds as drivers/ spells them: one spelling. (A list written here had `nan` where
// drivers says `nan_code`, and `kind: nan` silently became `stuck`.)
std::vector<const char*> fault_kind_names() {
    std::vector<const char*> out;
    for (int i = 0; i < 256; ++i) {
        const char* n = drivers::to_string(static_cast<drivers::Fault::Kind>(i));
        if (std::string_view(n) == "unknown") break;
        out.push_back(n);
    }
    return out;
}
}  // namespace

void read_faults(Reader& parent, const std::string& key, std::vector<drivers::Fault>& out) {
    static const std::vector<const char*> kinds = fault_kind_names();
    for (Reader& f : parent.list(key)) {
        drivers::Fault fault{};
        const std::string kind = f.choice("kind", "stuck", kinds);
        drivers::parse_fault_kind(kind.c_str(), fault.kind);
        const std::string sig = f.choice("signal", "accel", {"chassis", "wheel", "road", "accel"});
        drivers::parse_signal(sig.c_str(), fault.signal);
        fault.start = f.number("start", 0.0, Range::at_least(0), "s");
        fault.duration = f.number("duration", 0.0, Range::at_least(0), "s");
        fault.magnitude = f.number("magnitude", 0.0, Range::any(), "(counts, m or m/s^2 RMS, s)");
        f.finish();
        out.push_back(fault);
    }
}

}  // namespace suspd::config::detail

namespace suspd::config {

std::unique_ptr<sim::Road> make_road(const RoadSpec& r) {
    // Only a regular file: a FIFO would block the run, a directory fails mid-read.
    if (r.type == "csv") detail::check_regular_file(r.csv);
    try {
        if (r.type == "sine") return sim::make_sine_road(r.sine);
        if (r.type == "bump") return sim::make_bump_road(r.bump);
        if (r.type == "iso8608") return sim::make_iso8608_road(r.iso);
        return sim::load_csv_road(r.csv);
    } catch (const std::exception& e) {
        throw ConfigError(e.what());
    }
}


}  // namespace suspd::config
