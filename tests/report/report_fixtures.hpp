// What the report's tests share: a recording header, ticks of known signals, the metrics
// the report must give for them, and the command run with its output captured.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "suspd/config/daemon_config.hpp"
#include "suspd/control/metrics.hpp"
#include "suspd/recording/recording.hpp"

namespace suspd::test::report {

using namespace suspd::daemon;
using suspd::control::Metrics;
using suspd::control::MetricsAccumulator;
using suspd::control::MetricsSample;
using suspd::control::Weighting;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kRate = 1000.0;

inline std::string config_text(const char* file) {
    return suspd::config::load_daemon_config(std::string(SUSPD_SOURCE_DIR) + "/config/" + file).text;
}

inline std::string header(const std::string& backend, const std::string& cfg, double rate = kRate) {
    nlohmann::json j = {{"suspd_version", "test"}, {"backend", backend}, {"rate_hz", rate},
                        {"controller", "smc-ndob"}, {"config", cfg}};
    return j.dump();
}

// The signals of one tick: acc = a sin(2 pi f t), x_chassis = 0.01 sin(2 pi f t), the wheel
// 0.1 mm above the road (tyre force kt * 1e-4 m), the valve at 5 + sin V.
inline TickRecord tick(std::uint64_t i, LoopState s, std::uint8_t controller, double a, double f = 5.0,
                       FaultCause c = FaultCause::None) {
    TickRecord r;
    r.tick = i;
    r.t_ns = 5'000'000'000 + static_cast<std::int64_t>(i) * 1'000'000;
    const double t = static_cast<double>(i) / kRate;
    const double sn = std::sin(2 * kPi * f * t);
    r.acc = a * sn;
    r.x_chassis = 0.01 * sn;
    r.x_wheel = 1e-4;
    r.x_road = 0.0;
    r.u_out = 5.0 + sn;
    r.state = s;
    r.controller = controller;
    r.fault = c;
    return r;
}

// The accumulator fed exactly what report feeds it for ticks [from, to).
inline Metrics expected(std::uint64_t from, std::uint64_t to, std::uint8_t controller, double a, Weighting w,
                        bool wheel = true) {
    MetricsAccumulator m(kRate, 0.04, w);
    const double load = (30.0 + 5.5) * 9.81;
    for (std::uint64_t i = from; i < to; ++i) {
        const TickRecord r = tick(i, LoopState::Armed, controller, a);
        MetricsSample s;
        s.acc = r.acc;
        s.x1 = r.x_chassis;
        s.deflection = wheel ? r.x_chassis - r.x_wheel : 0.0;
        s.tire_force = wheel ? std::fmin(190000.0 * (r.x_wheel - r.x_road), load) : 0.0;
        s.static_load = load;
        m.add(s);
    }
    return m.result();
}

inline void put(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// run_report_command with stdout captured.
inline int run_report(const ReportArgs& a, std::string& out) {
    std::ostringstream cap;
    std::streambuf* old = std::cout.rdbuf(cap.rdbuf());
    const int rc = run_report_command(a);
    std::cout.rdbuf(old);
    out = cap.str();
    return rc;
}

// Debian's python3, as CMake found it ("" when none).
inline const std::string kPython = SUSPD_TEST_PYTHON;

inline bool python_has_matplotlib() {
    return !kPython.empty() && std::system(("'" + kPython + "' -c 'import matplotlib' >/dev/null 2>&1").c_str()) == 0;
}

}  // namespace suspd::test::report
