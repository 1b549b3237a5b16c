// web.listen: the parser, and the loader's refusals (file:line, like every config error).
#include <catch2/catch.hpp>

#include <fstream>

#include "socket_helpers.hpp"
#include "suspd/config/daemon_config.hpp"
#include "suspd/config/web_listen.hpp"

using suspd::config::parse_web_listen;

TEST_CASE("web/listen: the three host forms, loopback and wildcard") {
    auto a = parse_web_listen("127.0.0.1:8080");
    REQUIRE(a);
    CHECK(a->host == "127.0.0.1");
    CHECK(a->port == 8080);
    CHECK(a->loopback);
    CHECK_FALSE(a->wildcard);
    CHECK(a->url_host() == "127.0.0.1");

    auto b = parse_web_listen("[::1]:9000");
    REQUIRE(b);
    CHECK(b->host == "::1");
    CHECK(b->ipv6);
    CHECK(b->loopback);
    CHECK(b->url_host() == "[::1]");

    auto c = parse_web_listen("localhost:1");
    REQUIRE(c);
    CHECK(c->loopback);

    auto d = parse_web_listen("192.168.1.5:65535");
    REQUIRE(d);
    CHECK_FALSE(d->loopback);

    CHECK(parse_web_listen("0.0.0.0:80")->wildcard);
    CHECK(parse_web_listen("[::]:80")->wildcard);
    CHECK(parse_web_listen("127.9.9.9:80")->loopback);
}

TEST_CASE("web/listen: malformed addresses are refused with a reason") {
    for (const char* bad : {"", "8080", ":8080", "127.0.0.1", "127.0.0.1:", "127.0.0.1:0", "127.0.0.1:65536",
                            "127.0.0.1:08080", "127.0.0.1:80x", "127.0.0.1:-1", "::1:8080", "[::1:8080", "[]:80",
                            "[fe80::1%eth0]:80", "example.org:80", "256.0.0.1:80", "1.2.3:80", "1.2.3.4.5:80",
                            "01.2.3.4:80", "1.2.3.4 :80", " 1.2.3.4:80", "[zz::]:80", "localhost.:80"}) {
        INFO(bad);
        std::string why;
        CHECK_FALSE(parse_web_listen(bad, &why));
        CHECK_FALSE(why.empty());
    }
    std::string why;
    (void)parse_web_listen("127.0.0.1:99999", &why);
    CHECK(why == "port '99999' is not a number in [1, 65535] (e.g. 127.0.0.1:8080, [::1]:8080 or localhost:8080)");
}

namespace {
std::string write(const suspd::test::TempDir& d, const std::string& name, const std::string& text) {
    const std::string p = d / name;
    std::ofstream(p) << text;
    return p;
}
std::string load_error(const std::string& path) {
    try {
        (void)suspd::config::load_daemon_config(path);
    } catch (const suspd::config::ConfigError& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST_CASE("web/listen: the loader reads web.* and refuses bad values at their line") {
    suspd::test::TempDir d;
    const auto ok = suspd::config::load_daemon_config(
        write(d, "ok.yaml", "web:\n  listen: 192.168.1.5:8080\n  token_file: token\n"));
    CHECK(ok.web.listen == "192.168.1.5:8080");
    CHECK(ok.web.token_file == d.path() + "/token");  // relative to the file naming it

    const auto off = suspd::config::load_daemon_config(write(d, "off.yaml", "loop:\n  rate: 1000\n"));
    CHECK(off.web.listen.empty());
    CHECK(off.web.token_file.empty());

    const std::string bad = write(d, "bad.yaml", "loop:\n  rate: 1000\nweb:\n  listen: 127.0.0.1:http\n");
    CHECK(load_error(bad) == bad + ":4:11: web.listen: port 'http' is not a number in [1, 65535] (e.g. "
                                   "127.0.0.1:8080, [::1]:8080 or localhost:8080)");

    const std::string lan = write(d, "lan.yaml", "web:\n  listen: 0.0.0.0:8080\n");
    CHECK(load_error(lan) == lan + ":2:11: web.listen: '0.0.0.0:8080' is reachable from other machines: set "
                                   "web.token_file too (a file holding a secret of at least 16 characters, chmod 600)");

    // Unquoted, [::1]:8080 is a YAML flow list: a syntax error in a file, a list from --set.
    const std::string v6 = write(d, "v6.yaml", "web:\n  listen: [::1]:8080\n");
    CHECK_THAT(load_error(v6), Catch::StartsWith(v6 + ":2:"));
    try {
        (void)suspd::config::load_daemon_config(write(d, "s6.yaml", "loop:\n  rate: 1000\n"),
                                                {{"web.listen", "[::1]:8080"}});
        FAIL("an unquoted IPv6 listen was taken");
    } catch (const suspd::config::ConfigError& e) {
        CHECK(std::string(e.what()) == "(--set) web.listen: an IPv6 address must be quoted: listen: \"[::1]:8080\"");
    }
    const auto quoted = suspd::config::load_daemon_config(write(d, "q.yaml", "web:\n  listen: \"[::1]:8080\"\n"));
    CHECK(quoted.web.listen == "[::1]:8080");

    const std::string typo = write(d, "typo.yaml", "web:\n  listn: 127.0.0.1:8080\n");
    CHECK_THAT(load_error(typo), Catch::Contains("web.listn"));

    // --set reaches it too.
    const auto set = suspd::config::load_daemon_config(write(d, "s.yaml", "loop:\n  rate: 1000\n"),
                                                       {{"web.listen", "127.0.0.1:9999"}});
    CHECK(set.web.listen == "127.0.0.1:9999");
}

TEST_CASE("web/listen: the shipped configs serve the page on the loopback") {
    const auto bench = suspd::config::load_daemon_config(std::string(SUSPD_SOURCE_DIR) + "/config/bench.yaml");
    CHECK(bench.web.listen == "127.0.0.1:8080");
    CHECK(bench.web.token_file.empty());
}
