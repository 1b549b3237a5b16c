// `record start NAME` on the running daemon's socket: inside recording.dir or not at all.
#include <ctime>

#include "daemon_process.hpp"

using namespace suspd;
using namespace suspd::test_process;
namespace fs = std::filesystem;

TEST_CASE("record start over the socket: a relative name lands in recording.dir, an escape is refused naming it") {
    const fs::path dir = Daemon::dir() / "recs";
    fs::create_directories(dir);
    Daemon d("recdir", {"--set", "recording.dir=" + dir.string()});
    REQUIRE(d.wait_log("READY"));
    daemon::ControlClient c((Daemon::dir() / "recdir.sock").string(), std::chrono::seconds(5));
    auto start = [&](const std::string& name) {
        return daemon::parse_reply(c.request(nlohmann::json{{"cmd", "record_start"}, {"file", name}}.dump()));
    };
    const auto up = start("../escape.rec");
    CHECK_FALSE(up.ok);
    CHECK(up.error == "record start: \"../escape.rec\": a name may not contain \"..\" (recordings go in " +
                          dir.string() + ")");
    const auto out = start((Daemon::dir() / "outside.rec").string());
    CHECK_FALSE(out.ok);
    CHECK_THAT(out.error, Catch::Contains("is outside the recording directory " + dir.string()));
    CHECK_FALSE(fs::exists(Daemon::dir() / "escape.rec"));
    CHECK_FALSE(fs::exists(Daemon::dir() / "outside.rec"));

    const auto in = start("day1/run.rec");
    INFO(in.error);
    REQUIRE(in.ok);
    CHECK(in.data["file"] == (dir / "day1" / "run.rec").string());
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    CHECK(daemon::parse_reply(c.request(R"({"cmd":"record_stop"})")).ok);
    ::kill(d.pid, SIGTERM);
    CHECK(WEXITSTATUS(d.wait_exit()) == 0);
    const Read r = read_recording((dir / "day1" / "run.rec").string());
    CHECK(r.ticks.size() > 100);
    CHECK(r.status.tail == daemon::TailState::Clean);
}

namespace {
// "YYYY-MM-DDTHH:MM:SS", a prefix of the header's ISO 8601 time: they compare as times do.
std::string utc_now_seconds() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    ::gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
    return buf;
}
}  // namespace

TEST_CASE("a recording started over the socket has its own start time and the gains then in force") {
    const fs::path dir = Daemon::dir() / "recs-header";
    fs::create_directories(dir);
    Daemon d("rechdr", {"--set", "recording.dir=" + dir.string()});
    REQUIRE(d.wait_log("READY"));
    daemon::ControlClient c((Daemon::dir() / "rechdr.sock").string(), std::chrono::seconds(5));
    auto ask = [&](const nlohmann::json& j) { return daemon::parse_reply(c.request(j.dump())); };
    const auto set = ask({{"cmd", "gains_set"}, {"values", {{"lambda", "17"}}}});
    INFO(set.error);
    REQUIRE(set.ok);
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // start-up's header is older than this
    const std::string before = utc_now_seconds();
    REQUIRE(ask({{"cmd", "record_start"}, {"file", "hdr.rec"}}).ok);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    REQUIRE(ask({{"cmd", "record_stop"}}).ok);
    ::kill(d.pid, SIGTERM);
    CHECK(WEXITSTATUS(d.wait_exit()) == 0);
    daemon::RecordingReader rd;
    REQUIRE(rd.open((dir / "hdr.rec").string()));
    const nlohmann::json h = nlohmann::json::parse(rd.header_json());
    CHECK(h["gains"]["lambda"] == 17.0);
    CHECK(h["controller"] == "smc-ndob");
    CHECK(h["tick_record"]["fields"].size() == 31);
    CHECK(h["daq"]["ai"].size() >= 1);
    // Refreshed at record start, not the daemon's start-up time (ISO 8601 sorts as time does).
    CHECK(h["start_time"].get<std::string>() >= before);
}
