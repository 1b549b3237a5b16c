// `record start NAME` on the running daemon's socket: inside recording.dir or not at all.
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
