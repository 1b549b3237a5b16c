#include "suspd/config/safe_output_config.hpp"

#include "config_tree.hpp"

namespace suspd::config {

using detail::Range;
using detail::Reader;

namespace {

// Reads one value with `read`, keeping the default (and saying so) when it cannot be read.
template <class F>
void lenient(SafeOutputConfig& out, F&& read) noexcept {
    try {
        read();
    } catch (const std::exception& e) {
        try {
            out.warnings.push_back(std::string(e.what()) + "; using the default");
        } catch (...) {
        }
    }
}

}  // namespace

SafeOutputConfig load_safe_output_config(const std::string& path) noexcept {
    SafeOutputConfig c;
    detail::ConfigTree tree;
    try {
        tree = detail::load_config_tree(path);
    } catch (const std::exception& e) {
        lenient(c, [&] { throw std::runtime_error(std::string(e.what()) + ": every value"); });
        return c;
    }
    const std::string file = tree.files.empty() ? path : tree.files.front();
    // Each section is reached separately: one unreadable part does not hide the others.
    auto sub = [&](std::initializer_list<const char*> keys) {
        YAML::Node n = tree.root;
        std::string p;
        for (const char* k : keys) {
            // reset(), not operator=: assigning a yaml-cpp Node writes into the node it refers to.
            const YAML::Node cur = n;  // const: a missing key must not be inserted
            n.reset(cur && cur.IsMap() ? cur[k] : YAML::Node());
            if (!p.empty()) p += '.';
            p += k;
        }
        return Reader(n, file, p, tree.origins);
    };
    lenient(c, [&] {
        Reader daq = sub({"daq"});
        c.backend = daq.choice("backend", c.backend, {"comedi", "sim"});
    });
    drivers::ChannelMap& m = c.channels;
    lenient(c, [&] { m.device = sub({"daq"}).string("device", m.device); });
    lenient(c, [&] { m.calibration_file = sub({"daq"}).string("calibration_file", m.calibration_file); });
    lenient(c, [&] { c.socket_path = sub({"socket"}).string("path", c.socket_path); });
    // As the daemon config reads it: the safe voltage defaults to the bias (the passive state).
    m.valve.safe_v = m.valve.bias_v;
    lenient(c, [&] {
        Reader v = sub({"channels", "valve"});
        drivers::ValveChannel& va = m.valve;  // each value kept as soon as it is read
        va.channel = static_cast<int>(v.integer("channel", va.channel, 0, 31));
        va.range = static_cast<int>(v.integer("range", va.range, 0, 15));
        va.v_min = v.number("v_min", va.v_min, Range::closed(-10, 10), "V");
        va.v_max = v.number("v_max", va.v_max, Range::closed(-10, 10), "V");
        va.bias_v = v.number("bias", va.bias_v, Range::closed(va.v_min, va.v_max), "V");
        va.safe_v = v.number("safe", va.bias_v, Range::closed(va.v_min, va.v_max), "V");
    });
    return c;
}

}  // namespace suspd::config
