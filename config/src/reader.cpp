#include "reader.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace suspd::config {

Override parse_override(const std::string& arg) {
    const auto eq = arg.find('=');
    if (eq == std::string::npos || eq == 0)
        throw ConfigError("--set " + arg + ": expected KEY=VALUE, e.g. --set gains.lambda=12");
    return {arg.substr(0, eq), arg.substr(eq + 1)};
}

namespace detail {

namespace {
std::string fmt(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

// Edit distance, for "did you mean".
std::size_t distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diag = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diag = up;
        }
    }
    return row[b.size()];
}
}  // namespace

std::string Range::describe() const {
    const bool lo = min > -1e299, hi = max < 1e299;
    if (lo && hi) return std::string(min_open ? "(" : "[") + fmt(min) + ", " + fmt(max) + (max_open ? ")" : "]");
    if (lo) return std::string(min_open ? "> " : ">= ") + fmt(min);
    if (hi) return std::string(max_open ? "< " : "<= ") + fmt(max);
    return "any finite number";
}

bool Range::contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (min_open ? !(v > min) : !(v >= min)) return false;
    if (max_open ? !(v < max) : !(v <= max)) return false;
    return true;
}

bool path_within(const std::string& path, const std::string& prefix) {
    if (prefix.empty()) return true;
    if (path.compare(0, prefix.size(), prefix) != 0) return false;
    return path.size() == prefix.size() || path[prefix.size()] == '.' || path[prefix.size()] == '[';
}

const std::string& Origins::file_of(const std::string& path) const {
    const std::string* best = &fallback;
    std::size_t best_len = 0;
    for (const auto& [p, f] : paths)
        if (p.size() >= best_len && path_within(path, p)) best = &f, best_len = p.size();
    return *best;
}

void Origins::record(const std::string& path, const std::string& file) {
    std::erase_if(paths, [&](const auto& e) { return path_within(e.first, path); });
    paths.emplace_back(path, file);
}

Reader::Reader(YAML::Node node, std::string file, std::string path, std::shared_ptr<const Origins> origins)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)), origins_(std::move(origins)) {
    if (node_ && !node_.IsNull() && !node_.IsMap())
        throw ConfigError(location(node_, path_) + (path_.empty() ? std::string("top level") : path_) +
                          ": expected a mapping of keys");
}

const std::string& Reader::file_of(const std::string& key) const {
    const YAML::Node& self = node_;
    const YAML::Node n = self && self.IsMap() ? self[key] : YAML::Node();
    // A value from --set or a request belongs to the file being loaded.
    if (!origins_ || !n || n.Mark().is_null()) return file_;
    return origins_->file_of(full(key));
}

std::string Reader::full(const std::string& key) const {
    if (key.empty()) return path_;
    return path_.empty() ? key : path_ + "." + key;
}

std::string Reader::location(const YAML::Node& n, const std::string& path) const {
    const YAML::Mark m = n.Mark();
    // Values that came from the command line or a request have no position in any file.
    if (m.is_null() || m.line < 0) return (!file_.empty() && file_[0] == '(') ? file_ + " " : "(--set) ";
    const std::string& file = origins_ ? origins_->file_of(path) : file_;
    return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": ";
}

std::string Reader::where(const std::string& key) const {
    const YAML::Node& self = node_;  // const: a lookup must not insert the key
    YAML::Node n = self && self.IsMap() ? self[key] : YAML::Node();
    if (n && n.IsDefined()) return location(n, full(key)) + full(key);
    return location(node_, path_) + full(key);
}

void Reader::fail(const std::string& key, const std::string& what) const {
    throw ConfigError(where(key) + ": " + what);
}

YAML::Node Reader::child(const std::string& key) {
    known_.push_back(key);
    used_.insert(key);
    if (!node_ || !node_.IsMap()) return YAML::Node();
    YAML::Node n = node_[key];
    return n;
}

bool Reader::has(const std::string& key) const {
    return node_ && node_.IsMap() && node_[key] && !node_[key].IsNull();
}

double Reader::number(const std::string& key, double def, Range r, const char* unit) {
    YAML::Node n = child(key);
    const std::string u = (unit && *unit) ? std::string(" ") + unit : std::string();
    double v = def;
    if (n && !n.IsNull()) {
        if (!n.IsScalar()) fail(key, "expected a number" + u);
        try {
            v = n.as<double>();
        } catch (const YAML::Exception&) {
            fail(key, "'" + n.Scalar() + "' is not a number; allowed " + r.describe() + u);
        }
    }
    if (!r.contains(v)) fail(key, fmt(v) + " is out of range; allowed " + r.describe() + u);
    return v;
}

long Reader::integer(const std::string& key, long def, long min, long max) {
    YAML::Node n = child(key);
    long v = def;
    const std::string allowed = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
    if (n && !n.IsNull()) {
        try {
            v = n.as<long>();
        } catch (const YAML::Exception&) {
            fail(key, "'" + (n.IsScalar() ? n.Scalar() : std::string("?")) + "' is not " + allowed);
        }
    }
    if (v < min || v > max) fail(key, std::to_string(v) + " is out of range; allowed " + allowed);
    return v;
}

bool Reader::boolean(const std::string& key, bool def) {
    YAML::Node n = child(key);
    if (!n || n.IsNull()) return def;
    try {
        return n.as<bool>();
    } catch (const YAML::Exception&) {
        fail(key, "'" + (n.IsScalar() ? n.Scalar() : std::string("?")) + "' is not true or false");
    }
}

std::string Reader::string(const std::string& key, const std::string& def) {
    YAML::Node n = child(key);
    if (!n || n.IsNull()) return def;
    if (!n.IsScalar()) fail(key, "expected a string");
    return n.Scalar();
}

std::string Reader::choice(const std::string& key, const std::string& def,
                           std::initializer_list<const char*> allowed) {
    return choice(key, def, std::span<const char* const>(allowed.begin(), allowed.size()));
}

std::string Reader::choice(const std::string& key, const std::string& def, std::span<const char* const> allowed) {
    const std::string v = string(key, def);
    std::string list;
    for (const char* a : allowed) {
        if (v == a) return v;
        list += (list.empty() ? "" : ", ") + std::string(a);
    }
    fail(key, "'" + v + "' is not allowed; allowed: " + list);
}

Reader Reader::section(const std::string& key, std::optional<std::string> file) {
    YAML::Node n = child(key);
    if (n && !n.IsNull() && !n.IsMap()) fail(key, "expected a mapping of keys");
    return Reader(n && n.IsMap() ? n : YAML::Node(YAML::NodeType::Map), file.value_or(file_), full(key), origins_);
}

std::vector<Reader> Reader::list(const std::string& key) {
    YAML::Node n = child(key);
    std::vector<Reader> out;
    if (!n || n.IsNull()) return out;
    if (!n.IsSequence()) fail(key, "expected a list");
    for (std::size_t i = 0; i < n.size(); ++i)
        out.emplace_back(n[i], file_, full(key) + "[" + std::to_string(i) + "]", origins_);
    return out;
}

std::vector<std::string> Reader::words(const std::string& key, const std::vector<std::string>& def) {
    YAML::Node n = child(key);
    if (!n || n.IsNull()) return def;
    std::vector<std::string> out;
    if (n.IsScalar()) {  // "a,b,c" is accepted too (handy with --set)
        std::string s = n.Scalar(), item;
        std::istringstream in(s);
        while (std::getline(in, item, ','))
            if (!item.empty()) out.push_back(item);
        return out;
    }
    if (!n.IsSequence()) fail(key, "expected a list of words");
    for (const auto& e : n) {
        if (!e.IsScalar()) fail(key, "expected a list of words");
        out.push_back(e.Scalar());
    }
    return out;
}

void Reader::finish() const {
    if (!node_ || !node_.IsMap()) return;
    for (const auto& kv : node_) {
        const std::string k = kv.first.Scalar();
        if (used_.count(k)) continue;
        std::string best;
        std::size_t bestd = 3;
        std::string allowed;
        for (const auto& cand : known_) {
            allowed += (allowed.empty() ? "" : ", ") + cand;
            const std::size_t d = distance(k, cand);
            if (d < bestd) bestd = d, best = cand;
        }
        std::string msg = location(kv.first, full(k)) + full(k) + ": unknown key";
        if (!best.empty()) msg += " (did you mean '" + best + "'?)";
        msg += "; allowed here: " + (allowed.empty() ? std::string("none") : allowed);
        throw ConfigError(msg);
    }
}

namespace {
// A value parsed from the command line carries marks of its own string; rebuild it
// without marks so that errors say "(--set)" instead of a bogus file position. A value
// may alias itself (`&a [*a]`): the depth bound turns that cycle into an error.
YAML::Node unmarked(const YAML::Node& n, int depth, const std::string& what) {
    if (depth > kMaxNesting)
        throw ConfigError(what + ": nested deeper than " + std::to_string(kMaxNesting) +
                          " levels (or an alias that contains itself)");
    if (n.IsScalar()) return YAML::Node(n.Scalar());
    if (n.IsSequence()) {
        YAML::Node out(YAML::NodeType::Sequence);
        for (const auto& e : n) out.push_back(unmarked(e, depth + 1, what));
        return out;
    }
    if (n.IsMap()) {
        YAML::Node out(YAML::NodeType::Map);
        for (const auto& kv : n) out[kv.first.Scalar()] = unmarked(kv.second, depth + 1, what);
        return out;
    }
    return YAML::Node();
}

// A dotted path of non-empty components ("gains.lambda"); anything else names the key.
std::vector<std::string> key_parts(const std::string& key) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (;;) {
        const std::size_t dot = key.find('.', start);
        parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
        if (parts.back().empty())
            throw ConfigError("--set '" + key + "': empty key component; expected a dotted path like gains.lambda");
        if (dot == std::string::npos) return parts;
        start = dot + 1;
    }
}
}  // namespace

YAML::Node parse_value(const std::string& text, const std::string& what) {
    YAML::Node parsed;
    try {
        parsed = YAML::Load(text);
    } catch (const YAML::DeepRecursion& e) {
        throw ConfigError(what + ": cannot parse the value: nested too deeply (depth " + std::to_string(e.depth()) + ")");
    } catch (const YAML::Exception& e) {
        throw ConfigError(what + ": cannot parse the value: " + e.msg);
    }
    return unmarked(parsed, 0, what);
}

void apply_overrides(YAML::Node& root, const std::vector<Override>& sets) {
    for (const auto& o : sets) {
        const std::vector<std::string> parts = key_parts(o.key);
        const YAML::Node value = parse_value(o.value, "--set " + o.key + "=" + o.value);
        if (!root.IsMap()) throw ConfigError("--set " + o.key + ": the top level is not a mapping of keys");
        // Walk the dotted path with fresh handles: assigning to a yaml-cpp Node rebinds it.
        std::vector<YAML::Node> chain{root};
        for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
            YAML::Node next = chain.back()[parts[i]];
            if (!next.IsDefined() || next.IsNull()) {
                chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
                next = chain.back()[parts[i]];
            }
            if (!next.IsMap())
                throw ConfigError("--set " + o.key + ": '" + parts[i] + "' is not a section");
            chain.push_back(next);
        }
        chain.back()[parts.back()] = value;
    }
}

}  // namespace detail
}  // namespace suspd::config
