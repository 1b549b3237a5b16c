#include "suspd/web/web_server.hpp"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include "suspd/protocol/control_client.hpp"
#include "suspd/protocol/control_protocol.hpp"
#include "suspd/web/assets.hpp"
#include "suspd/web/gain_table_json.hpp"
#include "suspd/web/request_guard.hpp"
#include "suspd/web/command_whitelist.hpp"

namespace suspd::web {

namespace {

using nlohmann::json;

constexpr std::size_t kMaxBody = 64 * 1024;
// Threads for HTTP connections: every open event stream holds one, and the other requests
// (page files, commands, a browser's parallel keep-alive connections) need their own.
constexpr std::size_t kHttpThreads = 24;

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

void reply_json(httplib::Response& res, int status, const json& body) {
    res.status = status;
    res.set_content(dump(body), "application/json");
}

std::optional<std::string> header(const httplib::Request& req, const char* name) {
    if (!req.has_header(name)) return std::nullopt;
    return req.get_header_value(name);
}

DaemonLinkOptions link_options(const WebServerOptions& o) {
    DaemonLinkOptions l = o.link;
    l.socket_path = o.socket_path;
    return l;
}

}  // namespace

WebServer::WebServer(WebServerOptions opt)
    : opt_(std::move(opt)),
      fanout_(opt_.max_streams, opt_.stream_queue),
      link_(link_options(opt_), fanout_),
      http_(std::make_unique<httplib::Server>()) {
    routes();
}

WebServer::~WebServer() { stop(); }

void WebServer::routes() {
    httplib::Server& s = *http_;
    s.new_task_queue = [] { return new httplib::ThreadPool(kHttpThreads); };
    s.set_payload_max_length(kMaxBody);
    s.set_keep_alive_timeout(2);
    s.set_read_timeout(5);
    // A page that stops reading blocks only its own stream's thread, this long, then loses it.
    s.set_write_timeout(5);
    s.set_default_headers({
        {"Cache-Control", "no-store"},
        {"X-Content-Type-Options", "nosniff"},
        {"Content-Security-Policy", "default-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'"},
        {"Referrer-Policy", "no-referrer"},  // the token may be in the page's URL
        {"X-Frame-Options", "DENY"},
    });

    s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
        RequestFacts f;
        f.method = req.method;
        f.path = req.path;
        f.host = header(req, "Host");
        f.origin = header(req, "Origin");
        f.x_suspd_request = header(req, "X-Suspd-Request");
        f.authorization = header(req, "Authorization");
        if (req.has_param("token")) f.token_param = req.get_param_value("token");
        config::WebListen l = opt_.listen;
        l.port = port_;
        const Verdict v = check_request(f, l, opt_.token);
        if (v.status == 200) return httplib::Server::HandlerResponse::Unhandled;
        spdlog::warn("{} {} from {}:{} refused ({}): {}", req.method, req.path, req.remote_addr, req.remote_port,
                     v.status, v.error);
        reply_json(res, v.status, {{"ok", false}, {"error", v.error}});
        return httplib::Server::HandlerResponse::Handled;
    });
    s.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
        // Our handlers set their own JSON bodies; this fills the library's bare ones (404, 413, ...).
        if (!res.body.empty()) return;
        std::string what = "HTTP " + std::to_string(res.status);
        if (res.status == 404) what = req.path + " is not here";
        if (res.status == 413) what = "the request body is longer than 64 KiB";
        reply_json(res, res.status, {{"ok", false}, {"error", what}});
    });

    for (const Asset& a : embedded_assets()) {
        const std::string path = a.path;
        s.Get(path, [this, path](const httplib::Request&, httplib::Response& res) {
            const auto body = find_asset(path, opt_.assets_dir);
            if (!body) {
                reply_json(res, 404, {{"ok", false}, {"error", path + " is not readable from --assets " + opt_.assets_dir}});
                return;
            }
            res.set_content(body->body, body->content_type.c_str());
        });
    }

    s.Get("/api/gain_table", [](const httplib::Request&, httplib::Response& res) {
        res.set_content(dump(gain_table_json()), "application/json");
    });

    s.Get("/api/status", [this](const httplib::Request&, httplib::Response& res) {
        try {
            daemon::ControlClient c(opt_.socket_path, opt_.command_timeout);
            const daemon::Reply r = daemon::parse_reply(c.request(daemon::encode_request({{"cmd", "status"}})));
            if (!r.ok) return reply_json(res, 502, {{"error", r.error}});
            res.set_content(dump(r.data), "application/json");
        } catch (const std::exception& e) {
            reply_json(res, 502, {{"error", e.what()}});
        }
    });

    s.Post("/api/command", [this](const httplib::Request& req, httplib::Response& res) {
        const std::string via = web_via(req.remote_addr, req.remote_port);
        const WebCommand c = web_command(req.body, via);
        if (!c.ok) return reply_json(res, 400, {{"ok", false}, {"error", c.error}});
        try {
            daemon::ControlClient cl(opt_.socket_path, opt_.command_timeout);
            const std::string line = cl.request(c.line);
            const daemon::Reply r = daemon::parse_reply(line);  // a reply, or a broken daemon (502)
            // At most 300 bytes of the request in the log: a 64 KiB body is the daemon's business.
            const std::string shown = c.line.size() > 301 ? c.line.substr(0, 300) + "..." : c.line.substr(0, c.line.size() - 1);
            spdlog::info("{}: {} -> {}", via, shown, r.ok ? "ok" : r.error);
            res.set_content(line, "application/json");
        } catch (const std::exception& e) {
            reply_json(res, 502, {{"ok", false}, {"error", e.what()}});
        }
    });

    s.Get("/api/events", [this](const httplib::Request& req, httplib::Response& res) {
        std::shared_ptr<EventFanout::Page> page = fanout_.open();
        if (!page)
            return reply_json(res, 503, {{"ok", false},
                                         {"error", "already " + std::to_string(fanout_.max_pages()) +
                                                       " event streams open: close a page"}});
        spdlog::info("event stream opened for {}:{} ({} open)", req.remote_addr, req.remote_port, fanout_.pages());
        struct State {
            bool greeted = false;
            std::uint64_t dropped = 0;
            std::chrono::steady_clock::time_point last_write = std::chrono::steady_clock::now();
        };
        auto st = std::make_shared<State>();
        res.set_header("X-Accel-Buffering", "no");
        res.set_chunked_content_provider(
            "text/event-stream",
            [page, st](std::size_t, httplib::DataSink& sink) {
                std::string out;
                // EventSource reconnects after this long when the stream breaks.
                if (!st->greeted) out = "retry: 1000\n\n", st->greeted = true;
                const auto events = page->take(std::chrono::milliseconds(500));
                if (!events) {
                    sink.done();  // shutting down
                    return true;
                }
                if (const std::uint64_t d = page->dropped(); d != st->dropped) {
                    out += ": this page fell behind and lost " + std::to_string(d - st->dropped) + " events\n\n";
                    st->dropped = d;
                }
                for (const SseEvent& e : *events) out += sse_text(e);
                const auto now = std::chrono::steady_clock::now();
                // A comment now and then: a closed page is only noticed when a write fails.
                if (out.empty() && now - st->last_write > std::chrono::seconds(2)) out = ": idle\n\n";
                if (out.empty()) return true;
                st->last_write = now;
                return sink.write(out.data(), out.size());
            },
            [page](bool) {});
    });
}

void WebServer::start() {
    const config::WebListen& l = opt_.listen;
    // localhost is bound as 127.0.0.1: a name that may resolve to either family would make
    // the address the page answers on depend on the resolver.
    const std::string bind_host = l.host == "localhost" ? "127.0.0.1" : l.host;
    if (l.port == 0) {
        port_ = http_->bind_to_any_port(bind_host);
        if (port_ <= 0) throw std::runtime_error("cannot listen on " + l.url_host() + " (any port)");
    } else {
        if (!http_->bind_to_port(bind_host, l.port))
            throw std::runtime_error("cannot listen on " + l.url_host() + ":" + std::to_string(l.port) +
                                     " (in use, or not an address of this machine?)");
        port_ = l.port;
    }
    link_.start();
    thread_ = std::thread([this] {
        http_->listen_after_bind();
        listen_returned_ = true;
    });
    // stop() right after start() must find the server running, or it would stop nothing.
    while (!http_->is_running() && !listen_returned_) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

void WebServer::stop() {
    fanout_.close();
    if (http_) http_->stop();
    if (thread_.joinable()) thread_.join();
    link_.stop();
}

}  // namespace suspd::web
