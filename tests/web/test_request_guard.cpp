// The checks before every handler: Host (DNS rebinding), X-Suspd-Request and Origin (CSRF),
// the token (Authorization or ?token=), and the token file's own checks.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <fstream>

#include "socket_helpers.hpp"
#include "suspd/web/request_guard.hpp"

using namespace suspd::web;

namespace {
suspd::config::WebListen listen(const char* text) { return *suspd::config::parse_web_listen(text); }
RequestFacts get(const char* host, const char* path = "/api/status") {
    RequestFacts r;
    r.method = "GET";
    r.path = path;
    r.host = host;
    return r;
}
RequestFacts post(const char* host) {
    RequestFacts r = get(host);
    r.method = "POST";
    r.x_suspd_request = "1";
    return r;
}
}  // namespace

TEST_CASE("web/guard: Host must name the listen address") {
    const auto lo = listen("127.0.0.1:8080");
    CHECK(host_allowed("127.0.0.1:8080", lo));
    CHECK(host_allowed("localhost:8080", lo));
    CHECK(host_allowed("[::1]:8080", lo));
    CHECK_FALSE(host_allowed("127.0.0.1:8081", lo));
    CHECK_FALSE(host_allowed("127.0.0.1", lo));
    CHECK_FALSE(host_allowed("evil.example:8080", lo));  // a rebound name
    CHECK_FALSE(host_allowed("evil.example", lo));
    CHECK_FALSE(host_allowed("127.0.0.2:8080", lo));
    CHECK_FALSE(host_allowed("", lo));
    CHECK_FALSE(host_allowed(":8080", lo));

    const auto lan = listen("192.168.1.5:80");
    CHECK(host_allowed("192.168.1.5:80", lan));
    CHECK_FALSE(host_allowed("localhost:80", lan));
    CHECK_FALSE(host_allowed("bench.lab:80", lan));

    const auto any = listen("0.0.0.0:8080");
    CHECK(host_allowed("192.168.1.5:8080", any));
    CHECK(host_allowed("[fe80::1]:8080", any));
    CHECK_FALSE(host_allowed("bench.lab:8080", any));
    CHECK_FALSE(host_allowed("localhost:8080", any));

    const auto v6 = listen("[::1]:8080");
    CHECK(host_allowed("[::1]:8080", v6));
    CHECK(host_allowed("localhost:8080", v6));

    CHECK(check_request(get("evil.example:8080"), lo, "").status == 403);
    RequestFacts none;
    none.method = "GET";
    CHECK(check_request(none, lo, "").status == 403);
    CHECK(check_request(get("localhost:8080"), lo, "").status == 200);
}

TEST_CASE("web/guard: a POST needs X-Suspd-Request: 1 and a same-origin Origin") {
    const auto lo = listen("127.0.0.1:8080");
    CHECK(check_request(post("127.0.0.1:8080"), lo, "").status == 200);
    auto r = post("127.0.0.1:8080");
    r.x_suspd_request.reset();
    const Verdict v = check_request(r, lo, "");
    CHECK(v.status == 403);
    CHECK(v.error == "a request that changes something needs the header X-Suspd-Request: 1");
    r.x_suspd_request = "yes";
    CHECK(check_request(r, lo, "").status == 403);

    r = post("127.0.0.1:8080");
    r.origin = "http://127.0.0.1:8080";
    CHECK(check_request(r, lo, "").status == 200);
    r.origin = "http://evil.example";
    CHECK(check_request(r, lo, "").status == 403);
    r.origin = "null";
    CHECK(check_request(r, lo, "").status == 403);
    r.origin = "http://localhost:8080";  // Origin must match this request's own Host
    CHECK(check_request(r, lo, "").status == 403);

    // A GET passes without the header (the page's files, the event stream).
    CHECK(check_request(get("127.0.0.1:8080"), lo, "").status == 200);
}

TEST_CASE("web/guard: with a token the page's own files pass without it, /api/ never does") {
    const auto lan = listen("192.168.1.5:8080");
    const std::string token = "0123456789abcdef0123";
    // <script src>, <link href> and the first load of / cannot carry the token.
    for (const char* path : {"/", "/app.js", "/app.css", "/vendor/uPlot.iife.min.js", "/favicon.ico"})
        CHECK(check_request(get("192.168.1.5:8080", path), lan, token).status == 200);
    for (const char* path : {"/api/status", "/api/events", "/api/gain_table", "/api/"})
        CHECK(check_request(get("192.168.1.5:8080", path), lan, token).status == 401);
    // A POST anywhere needs the token (and its header), even outside /api/.
    auto p = post("192.168.1.5:8080");
    p.path = "/app.js";
    CHECK(check_request(p, lan, token).status == 401);
    // The Host check still comes first for the page's files.
    CHECK(check_request(get("evil.example:8080", "/"), lan, token).status == 403);
}

TEST_CASE("web/guard: with a token every request carries it, as a header or ?token=") {
    const auto lan = listen("192.168.1.5:8080");
    const std::string token = "0123456789abcdef0123";
    auto r = get("192.168.1.5:8080");
    CHECK(check_request(r, lan, token).status == 401);
    r.authorization = "Bearer " + token;
    CHECK(check_request(r, lan, token).status == 200);
    r.authorization = "Bearer " + token + "x";
    CHECK(check_request(r, lan, token).status == 401);
    r.authorization = "Basic " + token;
    CHECK(check_request(r, lan, token).status == 401);
    r.authorization.reset();
    r.token_param = token;
    CHECK(check_request(r, lan, token).status == 200);
    r.token_param = token.substr(1);
    CHECK(check_request(r, lan, token).status == 401);
    // The Host check comes first: a wrong host is 403 whatever the token.
    auto bad = get("evil.example:8080");
    bad.token_param = token;
    CHECK(check_request(bad, lan, token).status == 403);
    // And a POST still needs its header with a valid token.
    auto p = post("192.168.1.5:8080");
    p.x_suspd_request.reset();
    p.token_param = token;
    CHECK(check_request(p, lan, token).status == 403);
}

TEST_CASE("web/guard: same_secret") {
    CHECK(same_secret("abc", "abc"));
    CHECK(same_secret("", ""));
    CHECK_FALSE(same_secret("abc", "abd"));
    CHECK_FALSE(same_secret("abc", "ab"));
    CHECK_FALSE(same_secret("ab", "abc"));
    CHECK_FALSE(same_secret("", "a"));
    CHECK_FALSE(same_secret(std::string("a\0b", 3), "a"));
}

namespace {
std::string token_file(const suspd::test::TempDir& d, const std::string& text, mode_t mode) {
    const std::string p = d / "token";
    ::unlink(p.c_str());
    std::ofstream(p) << text;
    ::chmod(p.c_str(), mode);
    return p;
}
std::string token_error(const std::string& path) {
    try {
        (void)read_token_file(path);
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST_CASE("web/guard: the token file is read trimmed, private, and long enough") {
    suspd::test::TempDir d;
    CHECK(read_token_file(token_file(d, "  0123456789abcdef\n", 0600)) == "0123456789abcdef");
    CHECK(read_token_file(token_file(d, "0123456789abcdef0123", 0400)) == "0123456789abcdef0123");
    const std::string open = token_file(d, "0123456789abcdef", 0640);
    CHECK(token_error(open) == "web.token_file " + open + ": readable by others than its owner: chmod 600 " + open);
    CHECK_THAT(token_error(token_file(d, "0123456789abcdef", 0604)), Catch::Contains("chmod 600"));
    CHECK_THAT(token_error(token_file(d, "\n \n", 0600)), Catch::EndsWith("is empty"));
    CHECK_THAT(token_error(token_file(d, "short-token", 0600)),
               Catch::Contains("the token is 11 characters, at least 16 are needed"));
    CHECK_THAT(token_error(token_file(d, "0123456789 abcdef", 0600)), Catch::Contains("white space"));
    CHECK_THAT(token_error(d / "missing"), Catch::Contains("No such file"));
    CHECK_THAT(token_error(d.path()), Catch::Contains(d.path()));
}
