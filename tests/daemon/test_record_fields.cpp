// The record field table: what every header lists, the CSV columns, docs/recording.md.
#include <catch2/catch.hpp>

#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "suspd/config/daemon_config.hpp"
#include "suspd/recording/record_fields.hpp"
#include "suspd/recording/recording.hpp"
#include "suspd/service/status_json.hpp"

using namespace suspd::daemon;

TEST_CASE("the header's tick fields decode a TickRecord's bytes to its members", "[recording][fields]") {
    TickRecord r;
    r.tick = 0x0102030405060708ull;
    r.t_ns = -123456789;
    r.counter[1] = 0xDEADBEEFu;
    r.ai[3] = 0x00ABCDEFu;
    r.acc = -9.81;
    r.S = 0.125;
    r.compute_us = 3.5f;
    r.fault = FaultCause::Stall;
    r.saturated = 1;
    r.missed = 77;
    r.road_cmd = -0.0125;
    unsigned char bytes[sizeof(TickRecord)];
    std::memcpy(bytes, &r, sizeof r);
    // Decode as a foreign reader would: only the header's JSON, no struct.
    const nlohmann::json layout = record_layout_json()["tick_record"];
    REQUIRE(layout["size"] == sizeof(TickRecord));
    auto at = [&](const std::string& name) {
        for (const auto& f : layout["fields"])
            if (f["name"] == name) return f;
        FAIL("no field " << name);
        return nlohmann::json();
    };
    auto get = [&]<class T>(const std::string& name, T) {
        const nlohmann::json f = at(name);
        REQUIRE(f["size"] == sizeof(T));
        T v;
        std::memcpy(&v, bytes + f["offset"].get<std::size_t>(), sizeof v);
        return v;
    };
    REQUIRE(get("tick", std::uint64_t{}) == r.tick);
    REQUIRE(get("t_ns", std::int64_t{}) == r.t_ns);
    REQUIRE(get("counter1", std::uint32_t{}) == 0xDEADBEEFu);
    REQUIRE(get("ai3", std::uint32_t{}) == 0x00ABCDEFu);
    REQUIRE(get("acc", double{}) == -9.81);
    REQUIRE(get("S", double{}) == 0.125);
    REQUIRE(get("compute_us", float{}) == 3.5f);
    REQUIRE(get("fault", std::uint8_t{}) == static_cast<std::uint8_t>(FaultCause::Stall));
    REQUIRE(get("saturated", std::uint8_t{}) == 1);
    REQUIRE(get("missed", std::uint32_t{}) == 77u);
    REQUIRE(get("road_cmd", double{}) == -0.0125);
    REQUIRE(at("road_cmd")["unit"] == "m");
    REQUIRE(at("road_cmd")["type"] == "float64");
    REQUIRE(at("fault")["values"].size() == 12);
    REQUIRE(at("fault")["values"][10] == "stall");
    REQUIRE(at("fault")["values"][11] == "road_following");
    REQUIRE(at("state")["values"] == nlohmann::json({"IDLE", "ARMED", "FAULT"}));
    REQUIRE(at("controller")["values"] == nlohmann::json({"passive", "smc", "smc-ndob"}));
    REQUIRE(record_layout_json()["event_record"]["kinds"].size() == 7);
    REQUIRE(record_layout_json()["event_record"]["kinds"][6] == "experiment");
}

TEST_CASE("version 3's tick fields are version 2's with road_cmd appended", "[recording][fields]") {
    // The reader widens a version-2 record by copying its 168 bytes: that is right only if
    // every field but the last lies within them and road_cmd starts where they end.
    REQUIRE(record_layout_json()["tick_record"]["size"] == 176);
    const RecordField& last = tick_fields().back();
    REQUIRE(last.name == "road_cmd");
    REQUIRE(last.offset == kTickRecordBytesV2);
    REQUIRE(last.offset + last.size == sizeof(TickRecord));
    REQUIRE(kTickFieldCount == kTickFieldCountV2 + 1);
    for (std::size_t i = 0; i < kTickFieldCountV2; ++i) {
        INFO(tick_fields()[i].name);
        REQUIRE(tick_fields()[i].offset + tick_fields()[i].size <= kTickRecordBytesV2);
    }
    // And the CSV column follows the table: the last one.
    REQUIRE(csv_columns().back() == "road_cmd[m]");
}

TEST_CASE("the CSV columns are t[s], then the header's field names with their units", "[recording][fields]") {
    const auto& cols = csv_columns();
    REQUIRE(cols.size() == tick_fields().size() + 1);
    REQUIRE(cols[0] == "t[s]");
    for (std::size_t i = 0; i < tick_fields().size(); ++i) {
        const RecordField& f = tick_fields()[i];
        REQUIRE(cols[i + 1] == (f.unit == "-" ? std::string(f.name) : std::string(f.name) + "[" + std::string(f.unit) + "]"));
    }
}

TEST_CASE("the recording header carries version, build, start time, layout and calibration", "[recording][fields]") {
    suspd::drivers::AiSlots slots;
    slots.count = 2;
    slots.signal[1] = suspd::drivers::AiSlots::Signal::Accel;
    slots.to_volts[1].c = {-10.0, 0.0003, 1e-9, 0.0};
    slots.to_volts[1].order = 2;
    slots.maxdata = 4095;
    const nlohmann::json h = recording_header(suspd::config::DaemonConfig{}, "sim", &slots);
    REQUIRE(h["suspd_version"] == "0.1.0");  // the project's version (CMakeLists.txt)
    REQUIRE(h["build"]["build_type"].is_string());
    REQUIRE(!h["build"]["git"].get<std::string>().empty());
    REQUIRE(std::regex_match(h["start_time"].get<std::string>(),
                             std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z)")));
    REQUIRE(h["backend"] == "sim");
    REQUIRE(h["rate_hz"] == 1000.0);
    REQUIRE(h["controller"] == "smc-ndob");
    REQUIRE(h["gains"].contains("lambda"));
    REQUIRE(h["tick_record"]["fields"].size() == kTickFieldCount);
    REQUIRE(h["daq"]["maxdata"] == 4095);
    REQUIRE(h["daq"]["ai"].size() == 2);
    REQUIRE(h["daq"]["ai"][1]["signal"] == "accel");
    REQUIRE(h["daq"]["ai"][1]["to_volts"]["coefficients"] == nlohmann::json({-10.0, 0.0003, 1e-9}));
    REQUIRE(!recording_header(suspd::config::DaemonConfig{}, "sim").contains("daq"));
}

TEST_CASE("docs/recording.md lists the tick fields exactly as the table does", "[recording][fields]") {
    std::ifstream f(std::string(SUSPD_SOURCE_DIR) + "/docs/recording.md");
    REQUIRE(f);
    std::string line;
    bool in = false;
    std::vector<std::string> rows;
    const std::regex row(R"(^\| `([^`]+)` \| (\S+) \| (\d+) \| (\d+) \| (\S+) \|)");
    while (std::getline(f, line)) {
        if (line == "<!-- tick-fields -->") in = true;
        else if (line == "<!-- /tick-fields -->") in = false;
        std::smatch m;
        if (in && std::regex_search(line, m, row))
            rows.push_back(m[1].str() + " " + m[2].str() + " " + m[3].str() + " " + m[4].str() + " " + m[5].str());
    }
    std::vector<std::string> want;
    for (const RecordField& r : tick_fields())
        want.push_back(std::string(r.name) + " " + std::string(r.type) + " " + std::to_string(r.offset) + " " +
                       std::to_string(r.size) + " " + std::string(r.unit));
    REQUIRE(rows == want);
}
