// `record start NAME` from the socket stays inside recording.dir (recording_path.hpp).
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "socket_helpers.hpp"
#include "suspd/service/recording_path.hpp"

using suspd::daemon::recording_path;
using suspd::test::TempDir;
namespace fs = std::filesystem;

namespace {
// The refusal for `name` under `dir` (empty when accepted).
std::string refusal(const std::string& dir, const std::string& name) { return recording_path(dir, name).error; }
}  // namespace

TEST_CASE("record start: a relative name goes under recording.dir, an absolute one inside it is taken as is",
          "[socket][recording_path]") {
    TempDir t;
    const std::string dir = t / "recs";
    fs::create_directory(dir);
    CHECK(recording_path(dir, "run1.rec").path == dir + "/run1.rec");
    CHECK(recording_path(dir + "/", "./run1.rec").path == dir + "/run1.rec");
    CHECK(recording_path(dir, dir + "/run2.rec").path == dir + "/run2.rec");
    CHECK(recording_path(dir, dir + "//./run2.rec").path == dir + "/run2.rec");
}

TEST_CASE("record start: subdirectories below recording.dir are created, 0750", "[socket][recording_path]") {
    TempDir t;
    const std::string dir = t / "recs";
    fs::create_directory(dir);
    const auto r = recording_path(dir, "2024/05/run.rec");
    REQUIRE(r.ok());
    CHECK(r.path == dir + "/2024/05/run.rec");
    struct stat st {};
    REQUIRE(::stat((dir + "/2024/05").c_str(), &st) == 0);
    CHECK(S_ISDIR(st.st_mode));
    CHECK((st.st_mode & 0027) == 0);  // no group write, nothing for others
    CHECK_FALSE(fs::exists(r.path));  // the file itself is the recorder's to create
    CHECK(recording_path(dir, dir + "/2024/06/run.rec").ok());
}

TEST_CASE("record start: names that leave recording.dir are refused, naming it", "[socket][recording_path]") {
    TempDir t;
    const std::string dir = t / "recs";
    fs::create_directory(dir);
    const std::string tail = " (recordings go in " + dir + ")";
    CHECK(refusal(dir, "../escape.rec") ==
          "record start: \"../escape.rec\": a name may not contain \"..\"" + tail);
    CHECK(refusal(dir, "sub/../../escape.rec") ==
          "record start: \"sub/../../escape.rec\": a name may not contain \"..\"" + tail);
    CHECK(refusal(dir, "a/../b.rec") == "record start: \"a/../b.rec\": a name may not contain \"..\"" + tail);
    CHECK(refusal(dir, dir + "/../escape.rec") ==
          "record start: \"" + dir + "/../escape.rec\": a name may not contain \"..\"" + tail);
    CHECK(refusal(dir, "/etc/suspd/bench.yaml") ==
          "record start: \"/etc/suspd/bench.yaml\" is outside the recording directory " + dir +
              "; give a name relative to it, or an absolute path inside it");
    // A sibling sharing the directory's name as a prefix is outside too.
    CHECK_THAT(refusal(dir, dir + "-other/x.rec"), Catch::Contains("is outside the recording directory " + dir));
    CHECK_FALSE(fs::exists(t / "escape.rec"));
    CHECK_FALSE(fs::exists(dir + "/sub"));  // nothing created for a refused name
}

TEST_CASE("record start: an empty name, a directory, a control character are refused", "[socket][recording_path]") {
    TempDir t;
    const std::string dir = t / "recs";
    fs::create_directory(dir);
    CHECK(refusal(dir, "") == "record start: an empty name; give a file name (recordings go in " + dir + ")");
    CHECK_THAT(refusal(dir, "sub/"), Catch::Contains("\"sub/\" names a directory, not a file"));
    CHECK_THAT(refusal(dir, "."), Catch::Contains("names a directory, not a file"));
    CHECK_THAT(refusal(dir, dir), Catch::Contains("is outside the recording directory"));  // the dir itself
    CHECK_THAT(refusal(dir, std::string("a\0/../../x", 10)), Catch::Contains("may not contain control characters"));
    CHECK_THAT(refusal(dir, "run\n1.rec"), Catch::Contains("may not contain control characters"));
}

TEST_CASE("record start: a symbolic link below recording.dir may not lead out of it", "[socket][recording_path]") {
    TempDir t;
    const std::string dir = t / "recs";
    fs::create_directory(dir);
    fs::create_directory(t / "outside");
    fs::create_directory_symlink(t / "outside", dir + "/out");
    fs::create_directory(dir + "/real");
    fs::create_directory_symlink(dir + "/real", dir + "/alias");
    CHECK(refusal(dir, "out/x.rec") == "record start: \"out/x.rec\": " + dir + "/out resolves to " +
                                           fs::canonical(t / "outside").string() +
                                           ", outside the recording directory " + dir);
    CHECK_THAT(refusal(dir, "out/new/x.rec"), Catch::Contains("resolves to"));
    CHECK_FALSE(fs::exists(t / "outside/new"));  // nothing created through the link
    CHECK_THAT(refusal(dir, dir + "/out/x.rec"), Catch::Contains("outside the recording directory"));
    CHECK(recording_path(dir, "alias/x.rec").path == dir + "/alias/x.rec");  // a link that stays inside is fine
    std::ofstream(dir + "/file") << "x";
    CHECK_THAT(refusal(dir, "file/x.rec"), Catch::Contains(dir + "/file is not a directory"));
}

TEST_CASE("record start: a recording.dir that does not exist is named", "[socket][recording_path]") {
    TempDir t;
    const std::string dir = t / "missing";
    CHECK_THAT(refusal(dir, "x.rec"),
               Catch::StartsWith("record start: the recording directory " + dir + " (recording.dir): "));
    CHECK_FALSE(fs::exists(dir));
    // A recording.dir that is itself a link (to a directory) is followed: it is the admin's.
    fs::create_directory(t / "real");
    fs::create_directory_symlink(t / "real", dir);
    CHECK(recording_path(dir, "x.rec").path == dir + "/x.rec");
    CHECK(recording_path(dir, "d/x.rec").ok());
    CHECK(fs::is_directory(t / "real/d"));
}

TEST_CASE("an experiment's own recording: its name and the UTC time, one plain file name",
          "[socket][recording_path]") {
    using suspd::daemon::experiment_recording_name;
    const std::time_t t = 1718445296;  // 2024-06-15 09:54:56 UTC (date -u -d @1718445296)
    CHECK(experiment_recording_name("paper-exp-bump", t) == "paper-exp-bump-20240615T095456Z.rec");
    CHECK(experiment_recording_name("run_2.b", t) == "run_2.b-20240615T095456Z.rec");
    // Separators, spaces, a leading dot and non-ASCII bytes become '_': nothing leaves the directory.
    CHECK(experiment_recording_name("../etc/x y", t) == "_._etc_x_y-20240615T095456Z.rec");
    CHECK(experiment_recording_name("\xc3\xbc", t) == "__-20240615T095456Z.rec");
    CHECK(experiment_recording_name("", t) == "experiment-20240615T095456Z.rec");
    CHECK(experiment_recording_name("e", t, 1) == "e-20240615T095456Z.rec");
    CHECK(experiment_recording_name("e", t, 2) == "e-20240615T095456Z-2.rec");
    CHECK(experiment_recording_name(std::string(300, 'a'), t) == std::string(128, 'a') + "-20240615T095456Z.rec");
    // Whatever the name, recording_path takes it inside the directory.
    TempDir d;
    const std::string dir = d / "recs";
    fs::create_directory(dir);
    const auto r = recording_path(dir, experiment_recording_name("../../x", t));
    REQUIRE(r.ok());
    CHECK(fs::path(r.path).parent_path() == fs::path(dir));
}
