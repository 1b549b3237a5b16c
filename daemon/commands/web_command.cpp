// `suspd web`: the browser's live scope and gain panel. A separate, unprivileged process: it
// reads the config for the control socket and web.*, subscribes to the daemon's telemetry
// and serves the page (web/web_server.hpp) until SIGINT or SIGTERM.
#include <poll.h>
#include <unistd.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "suspd/config/daemon_config.hpp"
#include "suspd/config/web_listen.hpp"
#include "suspd/service/notify.hpp"
#include "suspd/service/signals.hpp"
#include "suspd/web/request_guard.hpp"
#include "suspd/web/web_server.hpp"

namespace suspd::daemon {

void add_web_command(CLI::App& app, WebArgs& a) {
    CLI::App* w = app.add_subcommand("web", "Serve the live scope and gain panel to a browser (web.listen)");
    w->add_option("--config", a.config, "Daemon configuration (its socket.path and web.*)")->required();
    w->add_option("--set", a.sets, "Override one config value: KEY=VALUE");
    w->add_option("--assets", a.assets, "Serve index.html, app.js and app.css from DIR instead of the built-in copies");
}

int run_web_command(const WebArgs& a) {
    web::WebServerOptions opt;
    try {
        std::vector<config::Override> sets;
        for (const auto& s : a.sets) sets.push_back(config::parse_override(s));
        const config::DaemonConfig cfg = config::load_daemon_config(a.config, sets);
        if (cfg.web.listen.empty()) {
            spdlog::error("web.listen is not set in {}: the web page is off; set web.listen: 127.0.0.1:8080", a.config);
            return kExitBadInput;
        }
        opt.listen = *config::parse_web_listen(cfg.web.listen);  // the loader has checked it
        if (!cfg.web.token_file.empty()) opt.token = web::read_token_file(cfg.web.token_file);
        opt.socket_path = cfg.socket.path;
        opt.assets_dir = a.assets;
    } catch (const std::exception& e) {
        spdlog::error("{}", e.what());
        return kExitBadInput;
    }
    if (!a.assets.empty())
        for (const char* f : {"index.html", "app.js", "app.css"})
            if (::access((a.assets + "/" + f).c_str(), R_OK) != 0) {
                spdlog::error("--assets {}: no readable {} there", a.assets, f);
                return kExitBadInput;
            }

    // Signals blocked before any thread starts, then taken from a signalfd (signals.hpp).
    std::string err;
    SignalFd sigs;
    if (!block_daemon_signals(&err) || !sigs.open(&err)) {
        spdlog::error("signals: {}", err);
        return kExitRunFailed;
    }
    web::WebServer server(opt);
    try {
        server.start();
    } catch (const std::exception& e) {
        spdlog::error("{}", e.what());
        return kExitBadInput;
    }
    const std::string url = "http://" + opt.listen.url_host() + ":" + std::to_string(server.port()) + "/";
    spdlog::info("serving {}{} for the daemon on {}", url, opt.token.empty() ? "" : "?token=... (web.token_file)",
                 opt.socket_path);
    notify_ready_status("serving " + url);
    for (;;) {
        pollfd p{sigs.fd(), POLLIN, 0};
        if (::poll(&p, 1, -1) < 0) continue;
        const auto s = sigs.read();
        if (!s) continue;
        if (s->signo == SIGHUP) {
            spdlog::info("SIGHUP: nothing to reload (restart suspd web to read its config again)");
            continue;
        }
        spdlog::info("{}: stopping", signal_name(s->signo));
        break;
    }
    notify_stopping();
    server.stop();
    return kExitOk;
}

}  // namespace suspd::daemon
