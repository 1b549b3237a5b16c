// One daemon per bench: the instance lock refuses a second holder and names the first.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>

#include "suspd/service/instance_lock.hpp"

using suspd::daemon::InstanceLock;

TEST_CASE("the instance lock admits one holder, names it to the next, and frees on release") {
    const auto dir = std::filesystem::temp_directory_path() / ("suspd-lock-" + std::to_string(::getpid()));
    const std::string path = (dir / "run/control.sock.lock").string();  // the directory is created
    CHECK(InstanceLock::holder(path) == 0);
    {
        InstanceLock first(path);
        CHECK(InstanceLock::holder(path) == ::getpid());
        try {
            InstanceLock second(path);
            FAIL("a second lock was granted");
        } catch (const std::runtime_error& e) {
            CHECK_THAT(e.what(), Catch::Contains("another suspd (pid " + std::to_string(::getpid()) + ")") &&
                                     Catch::Contains("systemctl stop suspd"));
        }
    }
    CHECK(InstanceLock::holder(path) == 0);
    InstanceLock again(path);  // released with the first
    std::filesystem::remove_all(dir);
}
