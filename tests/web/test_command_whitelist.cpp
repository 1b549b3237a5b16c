// POST /api/command: only the listed commands reach the daemon, each with the web's "via";
// a "via" from the page itself is refused.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "suspd/web/command_whitelist.hpp"

using namespace suspd::web;
using nlohmann::json;

TEST_CASE("web/command: a listed command is forwarded with the web's via") {
    const WebCommand c = web_command(R"({"cmd":"gains_set","values":{"lambda":"12"}})", "web 127.0.0.1:51234");
    REQUIRE(c.ok);
    REQUIRE(c.line.back() == '\n');
    const json j = json::parse(c.line);
    CHECK(j == json{{"cmd", "gains_set"}, {"values", {{"lambda", "12"}}}, {"via", "web 127.0.0.1:51234"}});
    for (const char* cmd : web_commands()) {
        INFO(cmd);
        CHECK(web_command(json{{"cmd", cmd}}.dump(), "web x").ok);
    }
    CHECK(web_commands().size() == 9);
}

TEST_CASE("web/command: what the page may not send") {
    for (const char* cmd : {"gains_load", "subscribe", "status", "shutdown", "", "ARM"}) {
        INFO(cmd);
        const WebCommand c = web_command(json{{"cmd", cmd}}.dump(), "web x");
        CHECK_FALSE(c.ok);
        CHECK_THAT(c.error, Catch::Contains("is not a command the web page may send"));
        CHECK(c.line.empty());
    }
    const WebCommand via = web_command(R"({"cmd":"arm","via":"web 10.0.0.1:1"})", "web 127.0.0.1:5");
    CHECK_FALSE(via.ok);
    CHECK(via.error == "\"via\" is set by the web server, not by the page");
    CHECK(web_command("{", "web x").error == "the request is not valid JSON");
    CHECK(web_command("", "web x").error == "the request is not valid JSON");
    CHECK(web_command("[\"arm\"]", "web x").error == "the request must be a JSON object like {\"cmd\":\"arm\"}");
    CHECK(web_command(R"({"cmd":1})", "web x").error == "the request has no string \"cmd\"");
    CHECK(web_command(R"({"name":"smc"})", "web x").error == "the request has no string \"cmd\"");
    CHECK(web_command(std::string(70000, ' '), "web x").error == "the request is longer than 65536 bytes");
    CHECK_FALSE(web_command("{\"cmd\":\"arm\xff\"}", "web x").ok);  // invalid UTF-8
}

TEST_CASE("web/command: the peer as via names it") {
    CHECK(web_via("127.0.0.1", 51234) == "web 127.0.0.1:51234");
    CHECK(web_via("::1", 8) == "web [::1]:8");
}
