// Plant files (plant_file.hpp): the bench-describing part of a `plant:` section, alone.
#include "suspd/config/plant_file.hpp"

#include <charconv>
#include <string_view>

#include "comment_text.hpp"
#include "suspd/config/gains_text.hpp"
#include "schema.hpp"
#include "suspd/config/plant_table.hpp"

namespace suspd::config {

namespace {
using detail::Range;
using detail::Reader;


}  // namespace

PlantValues load_plant_file(const std::string& path) {
    return detail::guarded_load(path, [&] {
        YAML::Node root = detail::load_file(path);
        if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
        Reader r(root, path, "");
        Reader air = r.section("air");
        PlantValues out;
        out.file = path;
        // Every present key is read against the table's bounds; finish() names a stray one.
        for (const PlantField& f : plant_fields()) {
            const std::string_view k(f.key);
            const bool nested = k.starts_with("air.");
            Reader& from = nested ? air : r;
            const std::string leaf(nested ? k.substr(4) : k);
            const bool present = from.has(leaf);
            // Read even when absent, so a stray key's message lists every allowed one.
            const double v = from.number(leaf, f.get(sim::PlantParams{}), Range{f.lo, f.hi, f.lo_open, f.hi_open}, f.unit);
            if (present) out.values.emplace_back(f.key, v);
        }
        air.finish();
        r.finish();
        return out;
    });
}

void apply_plant_values(const PlantValues& v, sim::PlantParams& p) {
    for (const auto& [key, value] : v.values)
        if (const PlantField* f = find_plant_field(key)) f->set(p, value);
}

std::string plant_file_text(const sim::PlantParams& p, const std::vector<std::string>& keys,
                            const std::string& comment) {
    std::string out = detail::comment_block(comment);
    std::string air;
    for (const std::string& k : keys) {
        const PlantField* f = find_plant_field(k);
        if (f == nullptr) continue;
        const std::string_view key(f->key);
        std::string line = number_text(f->get(p));
        if (*f->unit != '\0') line += "  # " + std::string(f->unit);
        if (key.starts_with("air.")) air += "  " + std::string(key.substr(4)) + ": " + line + "\n";
        else out += std::string(key) + ": " + line + "\n";
    }
    if (!air.empty()) out += "air:\n" + air;
    return out;
}

}  // namespace suspd::config
