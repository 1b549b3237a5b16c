// The web server in-process (port 0 on the loopback) in front of a fake control socket:
// the page's files and headers, the guard's refusals over HTTP, status and command
// forwarding with "via", the event stream, and a stalled page that slows nobody.
#include <catch2/catch.hpp>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "fake_daemon.hpp"
#include "socket_helpers.hpp"
#include "suspd/web/web_server.hpp"
#include "web_test_util.hpp"

using namespace suspd;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

web::WebServerOptions options(const std::string& socket, const std::string& token = "") {
    web::WebServerOptions o;
    o.listen = *config::parse_web_listen("127.0.0.1:1");
    o.listen.port = 0;
    o.socket_path = socket;
    o.token = token;
    o.link.retry = 100ms;
    o.link.status_period = 100ms;
    o.command_timeout = 2000ms;
    return o;
}

httplib::Headers post_headers() { return {{"X-Suspd-Request", "1"}}; }

std::string file_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

TEST_CASE("web/server: the page's files, with the security headers") {
    test::TempDir d;
    web::WebServer srv(options(d / "ctl.sock"));
    srv.start();
    httplib::Client cli("127.0.0.1", srv.port());
    auto r = cli.Get("/");
    REQUIRE(r);
    CHECK(r->status == 200);
    CHECK(r->get_header_value("Content-Type") == "text/html; charset=utf-8");
    CHECK(r->body == file_text(std::string(SUSPD_SOURCE_DIR) + "/daemon/web/assets/index.html"));
    CHECK(r->get_header_value("Cache-Control") == "no-store");
    CHECK(r->get_header_value("X-Content-Type-Options") == "nosniff");
    CHECK_THAT(r->get_header_value("Content-Security-Policy"), Catch::StartsWith("default-src 'self'"));

    auto js = cli.Get("/vendor/uPlot.iife.min.js");
    REQUIRE(js);
    CHECK(js->status == 200);
    CHECK(js->get_header_value("Content-Type") == "text/javascript; charset=utf-8");
    CHECK(js->body == file_text(std::string(SUSPD_SOURCE_DIR) + "/node_modules/uplot/dist/uPlot.iife.min.js"));
    for (const char* p : {"/app.js", "/app.css", "/vendor/uPlot.min.css"}) {
        INFO(p);
        auto a = cli.Get(p);
        REQUIRE(a);
        CHECK(a->status == 200);
    }
    auto missing = cli.Get("/../etc/passwd");
    REQUIRE(missing);
    CHECK(missing->status == 404);
    CHECK(missing->get_header_value("Cache-Control") == "no-store");

    auto table = cli.Get("/api/gain_table");
    REQUIRE(table);
    CHECK(table->status == 200);
    CHECK(json::parse(table->body)[0]["key"] == "lambda");
}

TEST_CASE("web/server: --assets serves the page's files from a directory") {
    test::TempDir d;
    std::ofstream(d / "index.html") << "<p>dev</p>";
    std::ofstream(d / "app.js") << "1";
    auto o = options(d / "ctl.sock");
    o.assets_dir = d.path();
    web::WebServer srv(o);
    srv.start();
    httplib::Client cli("127.0.0.1", srv.port());
    CHECK(cli.Get("/")->body == "<p>dev</p>");
    std::ofstream(d / "index.html") << "<p>edited</p>";  // read on every request
    CHECK(cli.Get("/")->body == "<p>edited</p>");
    CHECK(cli.Get("/app.css")->status == 404);
    CHECK(cli.Get("/vendor/uPlot.min.css")->status == 200);  // always the built-in copy
}

TEST_CASE("web/server: Host, CSRF and token refusals over HTTP") {
    test::TempDir d;
    web::WebServer srv(options(d / "ctl.sock"));
    srv.start();
    httplib::Client cli("127.0.0.1", srv.port());
    auto r = cli.Get("/", {{"Host", "evil.example:" + std::to_string(srv.port())}});
    REQUIRE(r);
    CHECK(r->status == 403);
    CHECK_THAT(json::parse(r->body)["error"].get<std::string>(), Catch::Contains("Host"));
    CHECK_THAT(r->get_header_value("Content-Security-Policy"), Catch::StartsWith("default-src 'self'"));
    CHECK(cli.Get("/", {{"Host", "localhost:" + std::to_string(srv.port())}})->status == 200);

    auto p = cli.Post("/api/command", R"({"cmd":"arm"})", "application/json");
    REQUIRE(p);
    CHECK(p->status == 403);
    httplib::Headers cross = post_headers();
    cross.emplace("Origin", "http://evil.example");
    CHECK(cli.Post("/api/command", cross, R"({"cmd":"arm"})", "application/json")->status == 403);

    test::TempDir d2;
    const std::string token = "0123456789abcdef0123";
    web::WebServer locked(options(d2 / "ctl.sock", token));
    locked.start();
    httplib::Client lc("127.0.0.1", locked.port());
    // The page's files load without it (a <script src> cannot carry it); the API does not.
    CHECK(lc.Get("/")->status == 200);
    CHECK(lc.Get("/app.js")->status == 200);
    CHECK(lc.Get("/vendor/uPlot.iife.min.js")->status == 200);
    CHECK(lc.Get("/api/gain_table")->status == 401);
    CHECK(lc.Get("/api/gain_table?token=wrong")->status == 401);
    CHECK(lc.Get("/api/events?token=wrong")->status == 401);
    CHECK(lc.Get(("/api/gain_table?token=" + token).c_str())->status == 200);
    CHECK(lc.Get("/api/gain_table", {{"Authorization", "Bearer " + token}})->status == 200);
    CHECK(lc.Get("/api/gain_table", {{"Authorization", "Bearer nope"}})->status == 401);
}

TEST_CASE("web/server: status and commands go to the daemon, with the web's via") {
    test::TempDir d;
    web::WebServer srv(options(d / "ctl.sock"));
    srv.start();
    httplib::Client cli("127.0.0.1", srv.port());

    // No daemon yet: 502 with the reason.
    auto away = cli.Get("/api/status");
    REQUIRE(away);
    CHECK(away->status == 502);
    CHECK_THAT(json::parse(away->body)["error"].get<std::string>(), Catch::Contains(d / "ctl.sock"));
    auto away_cmd = cli.Post("/api/command", post_headers(), R"({"cmd":"arm"})", "application/json");
    CHECK(away_cmd->status == 502);
    CHECK(json::parse(away_cmd->body)["ok"] == false);

    test::FakeDaemon fake(d / "ctl.sock");
    auto st = cli.Get("/api/status");
    REQUIRE(st);
    CHECK(st->status == 200);
    CHECK(json::parse(st->body)["tick"] == 1234);

    httplib::Headers h = post_headers();
    h.emplace("Origin", "http://127.0.0.1:" + std::to_string(srv.port()));
    auto ok = cli.Post("/api/command", h, R"({"cmd":"gains_set","values":{"lambda":"12"}})", "application/json");
    REQUIRE(ok);
    CHECK(ok->status == 200);
    CHECK(json::parse(ok->body) == json{{"ok", true}, {"data", {{"tick", 42}}}});
    const auto seen = fake.commands();
    REQUIRE(seen.size() == 1);
    const json line = json::parse(seen[0]);
    CHECK(line["cmd"] == "gains_set");
    CHECK(line["values"]["lambda"] == "12");
    CHECK_THAT(line["via"].get<std::string>(), Catch::Matches("web 127\\.0\\.0\\.1:[0-9]+"));

    for (const char* bad : {R"({"cmd":"gains_load","file":"/etc/shadow"})", R"({"cmd":"subscribe"})",
                            R"({"cmd":"arm","via":"web 1.2.3.4:5"})", "not json"}) {
        INFO(bad);
        auto r = cli.Post("/api/command", post_headers(), bad, "application/json");
        REQUIRE(r);
        CHECK(r->status == 400);
        CHECK(json::parse(r->body)["ok"] == false);
    }
    CHECK(fake.commands().size() == 1);  // none of those reached the daemon
    auto big = cli.Post("/api/command", post_headers(), std::string(70 * 1024, ' '), "application/json");
    REQUIRE(big);
    CHECK(big->status == 413);
}

TEST_CASE("web/server: the event stream carries link, status, frame and stats") {
    test::TempDir d;
    auto o = options(d / "ctl.sock");
    web::WebServer srv(o);
    srv.start();
    // The daemon is away: the page hears so at once.
    const std::string before = test::read_events(srv.port(), [](const std::string& t) {
        return t.find("\"connected\":false") != std::string::npos;
    }, 3000ms);
    CHECK_THAT(before, Catch::StartsWith("retry: 1000\n\n"));
    CHECK_THAT(before, Catch::Contains("event: link\ndata: {\"connected\":false,"));
    CHECK_THAT(before, Catch::Contains(d / "ctl.sock"));

    test::FakeDaemon fake(d / "ctl.sock");
    const std::string text = test::read_events(srv.port(), [](const std::string& t) {
        return test::count(t, "event: frame\n") >= 20 && test::count(t, "event: stats\n") >= 1 &&
               t.find("event: status\n") != std::string::npos &&
               t.find("\"connected\":true") != std::string::npos;
    }, 10000ms);
    CHECK(test::count(text, "event: frame\n") >= 20);
    CHECK(test::count(text, "event: stats\n") >= 1);
    CHECK_THAT(text, Catch::Contains("event: status\ndata: {\"controller\":\"smc-ndob\",\"state\":\"IDLE\",\"tick\":1234}\n\n"));
    CHECK_THAT(text, Catch::Contains("event: link\ndata: {\"connected\":true,"));
    // Frames verbatim, as the daemon wrote them.
    CHECK_THAT(text, Catch::Matches("(.|\n)*event: frame\ndata: \\{\"kind\":\"frame\",\"seq\":[0-9]+,\"tick\":[0-9]+,\"t\":\\[0\\.0\\],(.|\n)*"));
}

TEST_CASE("web/server: at most max_streams event streams, then 503") {
    test::TempDir d;
    auto o = options(d / "ctl.sock");
    o.max_streams = 2;
    web::WebServer srv(o);
    srv.start();
    std::atomic<bool> stop{false};
    auto hold = [&] { test::read_events(srv.port(), [&](const std::string&) { return stop.load(); }, 20000ms); };
    std::thread a(hold), b(hold);
    while (srv.events().pages() < 2) std::this_thread::sleep_for(10ms);
    httplib::Client cli("127.0.0.1", srv.port());
    auto third = cli.Get("/api/events");
    REQUIRE(third);
    CHECK(third->status == 503);
    CHECK_THAT(json::parse(third->body)["error"].get<std::string>(), Catch::Contains("already 2 event streams open"));
    stop = true;
    // The holders notice at their next event (status is not published while the daemon is
    // away; the idle comment comes every 2 s).
    a.join();
    b.join();
    CHECK(web::WebServerOptions{}.max_streams == 8);
}

TEST_CASE("web/server: a page that never reads slows neither the other pages nor the daemon link") {
    test::TempDir d;
    test::FakeDaemon fake(d / "ctl.sock");
    auto o = options(d / "ctl.sock");
    o.stream_queue = 64;
    web::WebServer srv(o);
    srv.start();
    // The stalled page: asks for the stream and never reads a byte.
    const int stalled = test::raw_connect(srv.port());
    REQUIRE(stalled >= 0);
    const std::string req = "GET /api/events HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(srv.port()) + "\r\n\r\n";
    REQUIRE(::send(stalled, req.data(), req.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(req.size()));
    while (srv.events().pages() < 1) std::this_thread::sleep_for(10ms);

    // Meanwhile another page reads for 3 s: it gets (nearly) every frame the daemon sent.
    const std::uint64_t sent0 = fake.frames_sent();
    const auto t0 = std::chrono::steady_clock::now();
    const std::string text = test::read_events(srv.port(), [](const std::string&) { return false; }, 3000ms);
    const std::uint64_t sent = fake.frames_sent() - sent0;
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::size_t got = test::count(text, "event: frame\n");
    INFO("sent " << sent << " frames in " << secs << " s, the reading page got " << got);
    CHECK(sent > 100);              // the daemon link kept reading (the fake sends ~100/s)
    CHECK(got * 2 >= sent);         // and the reading page was fed all along (a stall: ~none for 5 s)
    CHECK(fake.subscribers() == 1);
    ::close(stalled);
}
