// The report's set-up from a recording's header: rate, measured channels, weighting,
// rattle space and tyre, each from the header's config where it has one.
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "suspd/config/daemon_config.hpp"
#include "suspd/config/metric_plant.hpp"
#include "suspd/control/types.hpp"
#include "suspd/offline/recorded_config.hpp"
#include "suspd/offline/report_detail.hpp"

namespace suspd::daemon::report_detail {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string string_at(const nlohmann::json& j, const char* key) {
    const auto it = j.find(key);
    return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

double number_at(const nlohmann::json& j, const char* key) {
    const auto it = j.find(key);
    return it != j.end() && it->is_number() ? it->get<double>() : kNaN;
}

// A channel counts as measured when the config's `channels:` section names it (a config
// without the section has the default wiring: all four).
MeasuredChannels measured_channels(const YAML::Node& root) {
    MeasuredChannels m;
    const YAML::Node ch = root.IsMap() ? root["channels"] : YAML::Node();
    if (!ch || !ch.IsMap()) return m;
    auto has = [&ch](const char* key) {
        const YAML::Node n = ch[key];
        if (!n || n.IsNull()) return false;
        if (n.IsScalar()) return n.Scalar() != "none" && !n.Scalar().empty();
        if (n.IsMap()) {
            const YAML::Node type = n["type"];
            if (type && type.IsScalar() && type.Scalar() == "none") return false;
        }
        return true;
    };
    m.chassis = has("chassis");
    m.wheel = has("wheel");
    m.road = has("road");
    m.accel = has("accel");
    return m;
}

}  // namespace

// What the header and its config give: rate, channels, weighting, rattle space, tyre.
Setup setup_from_header(RecordingReport& rep, std::string_view header, const ReportOptions& opt) {
    Setup s;
    const nlohmann::json j = nlohmann::json::parse(header, nullptr, false);
    nlohmann::json h = j.is_object() ? j : nlohmann::json::object();
    if (!j.is_object()) rep.warnings.push_back("the header is not a JSON object: defaults assumed");
    rep.backend = string_at(h, "backend");
    rep.suspd_version = string_at(h, "suspd_version");

    // The config: the loaded DaemonConfig for the values, the YAML for what it names.
    config::DaemonConfig cfg;  // defaults when there is none
    bool have_cfg = false;
    std::string cfg_weighting;
    const std::string text = string_at(h, "config");
    if (text.empty()) {
        rep.warnings.push_back("the header holds no config: the default wiring, design model and rattle space assumed");
    } else {
        YAML::Node root;
        bool parsed = false;
        try {
            root = YAML::Load(text);
            parsed = true;
        } catch (const std::exception& e) {
            rep.warnings.push_back(std::string("the header's config is not YAML (") + e.what() + "): defaults assumed");
        }
        if (parsed) {
            s.channels = measured_channels(root);
            try {
                const YAML::Node m = root.IsMap() ? root["metrics"] : YAML::Node();
                const YAML::Node w = m && m.IsMap() ? m["weighting"] : YAML::Node();
                if (w && w.IsScalar()) cfg_weighting = w.Scalar();
            } catch (const std::exception&) {
            }
            try {
                cfg = load_recorded_config(text);
                have_cfg = true;
            } catch (const std::exception& e) {
                rep.warnings.push_back(std::string("the recording's config does not load here (") + e.what() +
                                       "): the design model and rattle space defaults assumed");
            }
        }
    }
    if (rep.backend.empty()) rep.backend = have_cfg ? cfg.backend : std::string();

    // Rate: the header's, else the config's loop rate.
    const double hr = number_at(h, "rate_hz");
    if (std::isfinite(hr) && hr > 0.0 && hr <= 1e6) {
        s.rate_hz = hr;
    } else {
        s.rate_hz = cfg.loop.rate_hz;
        rep.warnings.push_back("the header has no usable rate_hz: " + std::to_string(s.rate_hz) + " Hz (the config's) assumed");
    }

    // Weighting: the option, else the config's metrics.weighting, else ISO 2631 Wk.
    if (!opt.weighting.empty()) {
        if (!control::parse_weighting(opt.weighting.c_str(), s.weighting))
            throw std::invalid_argument("unknown weighting " + opt.weighting);
        s.weighting_source = "--weighting";
    } else if (!cfg_weighting.empty()) {
        // The loader's value (validated) when the config loaded; else the text's word.
        if (have_cfg) {
            s.weighting = cfg.metrics_weighting;
            s.weighting_source = "config";
        } else if (control::parse_weighting(cfg_weighting.c_str(), s.weighting)) {
            s.weighting_source = "config";
        } else {
            rep.warnings.push_back("the config's metrics.weighting '" + cfg_weighting + "' is unknown: iso2631-wk used");
        }
    }

    // Rattle space and tyre: the same answer the live telemetry gives (metric_plant.hpp).
    const config::MetricPlant plant = config::metric_plant(cfg, rep.backend, have_cfg);
    if (!plant.warning.empty()) rep.warnings.push_back(plant.warning);
    s.xR = plant.xR;
    s.tyre = {plant.kt, plant.ms, plant.mu, plant.g, plant.source};

    // A weighting the rate cannot carry (the Annex A filters need fs well above their
    // 100 Hz band limit): Eq. (46), which any rate can, said so.
    try {
        (void)control::MetricsAccumulator(s.rate_hz, s.xR, s.weighting);
    } catch (const std::exception& e) {
        rep.warnings.push_back(std::string(control::to_string(s.weighting)) + " at " + std::to_string(s.rate_hz) +
                               " Hz: " + e.what() + "; paper-eq46 used");
        s.weighting = control::Weighting::PaperEq46;
        s.weighting_source += ", fallback";
        (void)control::MetricsAccumulator(s.rate_hz, s.xR, s.weighting);  // throws: the recording is unusable
    }
    s.load = (s.tyre.ms + s.tyre.mu) * s.tyre.g;
    if (!(std::isfinite(s.load) && s.load > 0.0)) s.load = 1.0;
    return s;
}

std::string controller_name(std::uint8_t c) {
    return c <= static_cast<std::uint8_t>(control::ControllerKind::SmcNdob)
               ? control::to_string(static_cast<control::ControllerKind>(c))
               : "controller " + std::to_string(c);
}

std::string fault_name(FaultCause c) {
    const std::string n = to_string(c);
    return n != "?" ? n : "cause " + std::to_string(static_cast<unsigned>(c));
}

}  // namespace suspd::daemon::report_detail
