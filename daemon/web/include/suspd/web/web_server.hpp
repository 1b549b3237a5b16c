// `suspd web`'s HTTP side: the page, its event stream and its few JSON endpoints, in front
// of the daemon's control socket.
//
// Why cpp-httplib with server-sent events: the stream is one-way (daemon -> page), SSE is
// plain HTTP that the browser's EventSource reconnects by itself, and commands are ordinary
// POSTs, so no WebSocket framing is needed; the library is a packaged header and library.
//
//   GET  /, /app.js, /app.css, /vendor/uPlot.iife.min.js, /vendor/uPlot.min.css
//   GET  /api/events      text/event-stream: frame, stats, gap, status, link (event_fanout.hpp)
//   GET  /api/status      the daemon's status data | 502 {"error"}
//   GET  /api/gain_table  gain_table_json.hpp
//   POST /api/command     command_whitelist.hpp; 200 the daemon's reply | 400 | 502
// Every request passes request_guard.hpp first (Host, CSRF, token: 403/401).
//
// \note Not real-time: a separate process that only talks to the daemon over its socket.
#pragma once
#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "suspd/config/web_listen.hpp"
#include "suspd/web/daemon_link.hpp"
#include "suspd/web/event_fanout.hpp"

namespace httplib {
class Server;
}

namespace suspd::web {

struct WebServerOptions {
    config::WebListen listen;     // port 0: any free port (port() says which)
    std::string token;            // empty: none needed (loopback only; the loader checks)
    std::string socket_path;      // the daemon's control socket
    std::string assets_dir;       // empty: the embedded page
    std::size_t max_streams = 8;  // GET /api/events at once; then 503
    std::size_t stream_queue = 512;  // events a page may fall behind by before it loses the oldest
    std::chrono::milliseconds command_timeout{5000};
    DaemonLinkOptions link{};     // socket_path is filled in from above
};

class WebServer {
public:
    explicit WebServer(WebServerOptions opt);
    ~WebServer();  // stop()
    WebServer(const WebServer&) = delete;
    WebServer& operator=(const WebServer&) = delete;

    // Binds the listen address (throws std::runtime_error naming it on failure), then starts
    // the daemon link and the HTTP thread.
    void start();
    void stop();
    int port() const { return port_; }
    EventFanout& events() { return fanout_; }

private:
    void routes();

    WebServerOptions opt_;
    EventFanout fanout_;
    DaemonLink link_;
    std::unique_ptr<httplib::Server> http_;
    int port_ = 0;
    std::atomic<bool> listen_returned_{false};
    std::thread thread_;
};

}  // namespace suspd::web
