// The telemetry's lines from records: bucket and frame sizes by tick count, min/max
// decimation that keeps a one-tick spike, NaN as null, segments whose metrics are the
// report's, the latency histogram's bins.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "suspd/config/metric_plant.hpp"
#include "suspd/control/metrics.hpp"
#include "suspd/service/telemetry_encoder.hpp"

using nlohmann::json;
using suspd::control::MetricsAccumulator;
using suspd::control::MetricsSample;
using suspd::daemon::LoopState;
using suspd::daemon::TelemetryEncoder;
using suspd::daemon::TelemetryOptions;
using suspd::daemon::TickRecord;

namespace {

TelemetryOptions options(double rate_hz) {
    TelemetryOptions o;
    o.rate_hz = rate_hz;
    o.plant.xR = 0.04;
    o.plant.kt = 200000.0;
    o.plant.ms = 300.0;
    o.plant.mu = 40.0;
    o.plant.g = 9.81;
    o.weighting = suspd::control::Weighting::PaperEq46;
    return o;
}

// A record of a quiet bench at tick n, ARMED under smc.
TickRecord quiet(std::uint64_t n) {
    TickRecord r;
    r.tick = n;
    r.state = LoopState::Armed;
    r.controller = 1;
    r.acc = 0.1 * std::sin(0.01 * static_cast<double>(n));
    r.x_chassis = 0.001 * std::sin(0.003 * static_cast<double>(n));
    r.x_wheel = 0.0005 * std::sin(0.007 * static_cast<double>(n));
    r.x_road = 0.0002 * std::cos(0.005 * static_cast<double>(n));
    r.road_cmd = 0.0002;
    r.u_out = 0.5;
    r.latency_us = 5.0f;
    return r;
}

struct Fed {
    std::vector<json> frames, stats;
};

Fed feed(TelemetryEncoder& enc, const std::vector<TickRecord>& records) {
    Fed f;
    std::vector<std::string> lines;
    for (const TickRecord& r : records) enc.add(r, 0, lines);
    for (const std::string& l : lines) {
        REQUIRE(l.find('\n') == std::string::npos);
        const json j = json::parse(l);
        (j.at("kind") == "frame" ? f.frames : f.stats).push_back(j);
    }
    return f;
}

std::vector<TickRecord> quiet_run(std::uint64_t first, std::uint64_t n) {
    std::vector<TickRecord> v;
    for (std::uint64_t i = 0; i < n; ++i) v.push_back(quiet(first + i));
    return v;
}

}  // namespace

TEST_CASE("at 1000 Hz: buckets of 5 ticks, a frame every 50 (10 points), stats every 1000", "[telemetry]") {
    TelemetryEncoder enc(options(1000.0));
    CHECK(enc.bucket_ticks() == 5);
    CHECK(enc.frame_ticks() == 50);
    CHECK(enc.stats_ticks() == 1000);
    const Fed f = feed(enc, quiet_run(1000, 2000));
    REQUIRE(f.frames.size() == 40);
    REQUIRE(f.stats.size() == 2);
    for (std::size_t i = 0; i < f.frames.size(); ++i) {
        const json& j = f.frames[i];
        CHECK(j["t"].size() == 10);
        for (const char* k : TelemetryEncoder::kSignalKeys) {
            CHECK(j[k]["min"].size() == 10);
            CHECK(j[k]["max"].size() == 10);
        }
        CHECK(j["tick"] == 1000 + 50 * (i + 1) - 1);  // the frame's last tick
        CHECK(j["t"][0].get<double>() == Approx((1000.0 + 50.0 * static_cast<double>(i)) / 1000.0));
        CHECK(j["t"][1].get<double>() - j["t"][0].get<double>() == Approx(0.005));
        CHECK(j["rate_hz"] == 1000.0);
        CHECK(j["points_hz"] == 200.0);
        CHECK(j["state"] == "ARMED");
        CHECK(j["controller"] == "smc");
        CHECK(j["fault"].is_null());
        CHECK(j["dropped"] == 0);
    }
    // Every line numbered in order, frames and stats together.
    std::vector<std::uint64_t> seqs;
    for (const json& j : f.frames) seqs.push_back(j["seq"]);
    for (const json& j : f.stats) seqs.push_back(j["seq"]);
    std::sort(seqs.begin(), seqs.end());
    for (std::size_t i = 0; i < seqs.size(); ++i) CHECK(seqs[i] == i + 1);
    CHECK(enc.next_seq() == 43);
}

TEST_CASE("the frame has exactly the contract's keys", "[telemetry]") {
    TelemetryEncoder enc(options(1000.0));
    std::vector<std::string> lines;
    for (const TickRecord& r : quiet_run(0, 50)) enc.add(r, 0, lines);
    REQUIRE(lines.size() == 1);
    const auto frame = nlohmann::ordered_json::parse(lines[0]);  // keeps the line's key order
    std::vector<std::string> keys;
    for (const auto& item : frame.items()) keys.push_back(item.key());
    CHECK(keys == std::vector<std::string>{"kind", "seq", "tick", "rate_hz", "points_hz", "t", "acc", "x1", "rsd",
                                           "rtf", "road", "road_cmd", "valve", "state", "controller", "fault",
                                           "segment", "dropped"});
    std::vector<std::string> seg;
    for (const auto& item : frame["segment"].items()) seg.push_back(item.key());
    CHECK(seg == std::vector<std::string>{"index", "state", "controller", "start_tick", "ticks", "seconds", "rms_acc",
                                          "wrms_acc", "peak_acc", "peak_x1", "peak_rsd", "peak_rtf"});
}

TEST_CASE("at other rates the sizes follow the tick counts", "[telemetry]") {
    SECTION("2000 Hz: buckets of 10, frames of 100 ticks") {
        TelemetryEncoder enc(options(2000.0));
        CHECK(enc.bucket_ticks() == 10);
        CHECK(enc.frame_ticks() == 100);
        CHECK(enc.stats_ticks() == 2000);
        const Fed f = feed(enc, quiet_run(0, 4000));
        CHECK(f.frames.size() == 40);
        CHECK(f.stats.size() == 2);
        for (const json& j : f.frames) CHECK(j["t"].size() == 10);
    }
    SECTION("250 Hz: a bucket per tick, frames of round(12.5) = 13 ticks") {
        TelemetryEncoder enc(options(250.0));
        CHECK(enc.bucket_ticks() == 1);
        CHECK(enc.frame_ticks() == 13);
        const Fed f = feed(enc, quiet_run(0, 260));
        REQUIRE(f.frames.size() == 20);
        for (const json& j : f.frames) CHECK(j["t"].size() == 13);
        CHECK(f.frames[1]["t"][0].get<double>() == Approx(13.0 / 250.0));
    }
    SECTION("a bucket that straddles a frame goes out with the next one") {
        TelemetryOptions o = options(1000.0);
        o.points_hz = 300.0;  // round(3.33) = 3 ticks: 16 buckets and 2 ticks over in the first 50
        TelemetryEncoder enc(o);
        CHECK(enc.bucket_ticks() == 3);
        const Fed f = feed(enc, quiet_run(0, 150));
        REQUIRE(f.frames.size() == 3);
        CHECK(f.frames[0]["t"].size() == 16);
        CHECK(f.frames[1]["t"].size() == 17);  // 48..98
        CHECK(f.frames[1]["t"][0].get<double>() == Approx(0.048));
        CHECK(f.frames[2]["t"].size() == 17);  // ticks 99..149
    }
    SECTION("a weighting the rate cannot carry falls back to Eq. (46), said so") {
        TelemetryOptions o = options(250.0);
        o.weighting = suspd::control::Weighting::Iso2631Wk;
        TelemetryEncoder enc(o);
        CHECK(enc.weighting() == suspd::control::Weighting::PaperEq46);
        CHECK(enc.warning().find("paper-eq46 used") != std::string::npos);
    }
    SECTION("bad rates are refused") {
        CHECK_THROWS_AS(TelemetryEncoder(options(0.0)), std::invalid_argument);
        TelemetryOptions o = options(1000.0);
        o.frame_hz = -1.0;
        CHECK_THROWS_AS(TelemetryEncoder(o), std::invalid_argument);
    }
}

TEST_CASE("decimation keeps a one-tick spike in its bucket's min and max", "[telemetry]") {
    TelemetryEncoder enc(options(1000.0));
    std::vector<TickRecord> run = quiet_run(0, 50);
    for (TickRecord& r : run) {
        r.acc = 0.0;
        r.u_out = 1.0;
    }
    run[17].acc = 42.0;    // bucket 3 (ticks 15..19)
    run[33].acc = -7.5;    // bucket 6 (ticks 30..34)
    run[49].u_out = -2.0;  // the last tick of the last bucket
    const Fed f = feed(enc, run);
    REQUIRE(f.frames.size() == 1);
    const json& acc = f.frames[0]["acc"];
    for (int b = 0; b < 10; ++b) {
        INFO("bucket " << b);
        CHECK(acc["max"][b].get<double>() == (b == 3 ? 42.0 : 0.0));
        CHECK(acc["min"][b].get<double>() == (b == 6 ? -7.5 : 0.0));
    }
    CHECK(f.frames[0]["valve"]["min"][9].get<double>() == -2.0);
    CHECK(f.frames[0]["valve"]["max"][9].get<double>() == 1.0);
}

TEST_CASE("the derived signals, and NaN as null", "[telemetry]") {
    const TelemetryOptions o = options(1000.0);
    TelemetryEncoder enc(o);
    TickRecord r = quiet(0);
    r.x_chassis = 0.01;
    r.x_wheel = 0.002;
    r.x_road = 0.001;
    const auto v = enc.signals(r);
    const double load = (300.0 + 40.0) * 9.81;
    CHECK(v[TelemetryEncoder::Rsd] == Approx(0.008 / 0.04));
    CHECK(v[TelemetryEncoder::Rtf] == Approx(200000.0 * 0.001 / load));
    r.x_wheel = 1.0;  // far off: the tyre force is capped at the static load (lift-off, Eq. 5)
    CHECK(enc.signals(r)[TelemetryEncoder::Rtf] == Approx(1.0));

    std::vector<TickRecord> run = quiet_run(0, 50);
    for (std::size_t i = 0; i < 5; ++i) run[i].x_chassis = std::numeric_limits<double>::quiet_NaN();  // bucket 0
    run[7].x_chassis = std::numeric_limits<double>::infinity();  // bucket 1: the others stand
    const Fed f = feed(enc, run);
    REQUIRE(f.frames.size() == 1);
    const json& fr = f.frames[0];
    CHECK(fr["x1"]["min"][0].is_null());
    CHECK(fr["x1"]["max"][0].is_null());
    CHECK(fr["rsd"]["min"][0].is_null());
    CHECK(fr["x1"]["max"][1].is_number());
    CHECK(fr["acc"]["min"][0].is_number());
}

TEST_CASE("segment metrics equal MetricsAccumulator's, and restart on a state or controller change", "[telemetry]") {
    const TelemetryOptions o = options(1000.0);
    TelemetryEncoder enc(o);
    const double load = o.plant.load();
    MetricsAccumulator ref(o.rate_hz, o.plant.xR, o.weighting);
    auto sample = [&](const TickRecord& r) {
        MetricsSample m;
        m.acc = r.acc;
        m.x1 = r.x_chassis;
        m.deflection = r.x_chassis - r.x_wheel;
        const double free = o.plant.kt * (r.x_wheel - r.x_road);
        m.tire_force = std::fmin(free, load);
        m.liftoff = free >= load;
        m.static_load = load;
        m.saturated = r.saturated != 0;
        return m;
    };
    std::vector<TickRecord> run;
    for (std::uint64_t n = 0; n < 3000; ++n) {
        TickRecord r = quiet(n);
        r.acc = 0.8 * std::sin(0.05 * static_cast<double>(n)) + (n == 1234 ? 5.0 : 0.0);
        if (n < 1000) r.state = LoopState::Idle, r.controller = 2;  // IDLE, smc-ndob selected
        else if (n < 2000) r.state = LoopState::Armed, r.controller = 2;
        else r.state = LoopState::Armed, r.controller = 0;  // passive
        run.push_back(r);
    }
    for (std::uint64_t n = 1000; n < 2000; ++n) ref.add(sample(run[n]));
    const Fed f = feed(enc, run);
    REQUIRE(f.frames.size() == 60);

    const json& idle = f.frames[19]["segment"];  // the last frame of ticks 0..999
    CHECK(idle["index"] == 0);
    CHECK(idle["state"] == "IDLE");
    CHECK(idle["controller"] == "smc-ndob");
    CHECK(idle["ticks"] == 1000);

    const json& armed = f.frames[39]["segment"];  // ticks 1000..1999 exactly
    CHECK(armed["index"] == 1);
    CHECK(armed["state"] == "ARMED");
    CHECK(armed["controller"] == "smc-ndob");
    CHECK(armed["start_tick"] == 1000);
    CHECK(armed["ticks"] == 1000);
    CHECK(armed["seconds"].get<double>() == Approx(1.0));
    const suspd::control::Metrics m = ref.result();
    CHECK(armed["rms_acc"].get<double>() == Approx(m.rms_acc).epsilon(1e-12));
    CHECK(armed["wrms_acc"].get<double>() == Approx(m.rms_acc_w).epsilon(1e-12));
    CHECK(armed["peak_acc"].get<double>() == Approx(m.peak_acc).epsilon(1e-12));
    CHECK(armed["peak_acc"].get<double>() > 4.0);  // the spike at 1234
    CHECK(armed["peak_x1"].get<double>() == Approx(m.peak_x1).epsilon(1e-12));
    CHECK(armed["peak_rsd"].get<double>() == Approx(m.peak_rsd).epsilon(1e-12));
    CHECK(armed["peak_rtf"].get<double>() == Approx(m.peak_rtf).epsilon(1e-12));

    const json& passive = f.frames[40]["segment"];
    CHECK(passive["index"] == 2);
    CHECK(passive["controller"] == "passive");
    CHECK(passive["start_tick"] == 2000);
    CHECK(passive["ticks"] == 50);
    CHECK(passive["peak_acc"].get<double>() < 1.0);  // the accumulator restarted
    CHECK(f.frames[40]["controller"] == "passive");
}

TEST_CASE("stats: counters, latency percentiles and the histogram's bins", "[telemetry]") {
    TelemetryOptions o = options(1000.0);
    o.stats_hz = 100.0;  // a stats line every 10 ticks
    TelemetryEncoder enc(o);
    const std::vector<float> lat = {0.5f, 1.0f, 1.5f, 4.99f, 5.0f, 99.0f, 1000.0f, 99999.0f, 100000.0f, -3.0f};
    std::vector<TickRecord> run;
    for (std::size_t i = 0; i < lat.size(); ++i) {
        TickRecord r = quiet(i);
        r.latency_us = lat[i];
        r.overruns = i == 4 ? 2u : 0u;
        r.missed = i == 4 ? 3u : 0u;
        if (i == 9) {
            r.state = LoopState::Fault;
            r.fault = suspd::daemon::FaultCause::Acceleration;
        }
        run.push_back(r);
    }
    std::vector<std::string> lines;
    for (const TickRecord& r : run) enc.add(r, 7, lines);
    REQUIRE(lines.size() == 1);
    const json s = json::parse(lines[0]);
    CHECK(s["kind"] == "stats");
    CHECK(s["tick"] == 9);
    CHECK(s["state"] == "FAULT");
    CHECK(s["fault"] == "acceleration");
    CHECK(s["overruns"] == 1);
    CHECK(s["missed_ticks"] == 3);
    CHECK(s["dropped"] == 7);
    CHECK(s["latency_hist"]["edges_us"] ==
          json::array({0, 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000, 100000}));
    // [0,1): 0.5 and -3; [1,2): 1, 1.5; [2,5): 4.99; [5,10): 5; [50,100): 99; [1000,2000): 1000;
    // [10000,100000): 99999; >= 100000: 100000.
    CHECK(s["latency_hist"]["counts"] == json::array({2, 2, 1, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 1}));
    CHECK(s["latency_us"]["max"].get<double>() == Approx(100000.0));
    CHECK(s["latency_us"]["p50"].get<double>() <= s["latency_us"]["p99"].get<double>());
    CHECK(s["latency_us"]["p50"].get<double>() == Approx(4.99).margin(0.11));
}
