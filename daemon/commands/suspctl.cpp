// suspctl: the operator's client for the running suspd, over its control socket.
//
//   suspctl [--socket PATH] [--timeout MS] status | arm | disarm | reset | controller NAME
//           | gains set KEY=VALUE... | gains load FILE | record start FILE | record stop
//
// Exit codes: 0 done; 1 the daemon refused (its reason on stderr); 2 usage error, cannot
// connect, no reply in time, or a reply that is not one.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "suspd/control/gain_table.hpp"
#include "suspd/protocol/control_protocol.hpp"
#include "suspd/protocol/control_client.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitRefused = 1;
constexpr int kExitTrouble = 2;

// The keys `gains set` takes, with units, bounds and help: from the one gain table.
std::string gains_set_help() {
    std::string h = "Set gains, validated like the gains file (e.g. lambda=12 eta=15). While ARMED a gain may\n"
                    "change by at most 2x per request. Keys:";
    for (const auto& f : suspd::control::gain_fields()) {
        char buf[256];
        if (f.type == suspd::control::GainType::Number)
            std::snprintf(buf, sizeof buf, "\n  %-18s %s%g, %g%s %s: %s", f.key, f.lo_open ? "(" : "[", f.lo, f.hi,
                          f.hi_open ? ")" : "]", f.unit, f.help);
        else if (f.type == suspd::control::GainType::Flag)
            std::snprintf(buf, sizeof buf, "\n  %-18s true|false: %s", f.key, f.help);
        else
            std::snprintf(buf, sizeof buf, "\n  %-18s %s|%s: %s", f.key, f.choices[0], f.choices[1], f.help);
        h += buf;
    }
    return h;
}

std::string pretty(const nlohmann::json& j) {
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

// What the command line said: the socket, the timeout and the command's words.
struct Args {
    std::string socket_path = "/run/suspd/control.sock";
    int timeout_ms = 2000;
    std::vector<std::string> words;
    std::string name, gains_file, record_file;
    std::vector<std::string> pairs;
};

// Each subcommand records its words; build_request() validates them (one rule set,
// shared with the tests).
void add_commands(CLI::App& app, Args& a) {
    std::vector<std::string>& words = a.words;
    std::string& name = a.name;
    std::vector<std::string>& pairs = a.pairs;
    std::string& gains_file = a.gains_file;
    std::string& record_file = a.record_file;
    for (const char* simple : {"status", "arm", "disarm", "reset"}) {
        static const std::map<std::string, std::string> help = {
            {"status", "Print state, tick, gains, latency, overruns, drops and last fault as JSON"},
            {"arm", "Arm the controller (IDLE -> ARMED)"},
            {"disarm", "Disarm: the valve goes to its safe voltage"},
            {"reset", "Clear a latched fault"}};
        app.add_subcommand(simple, help.at(simple))->fallthrough()->callback([&words, simple] { words = {simple}; });
    }
    app.add_subcommand("controller", "Select the control law (passive | smc | smc-ndob; while IDLE)")
        ->fallthrough()
        ->callback([&] { words = {"controller", name}; })
        ->add_option("NAME", name, "passive, smc or smc-ndob")
        ->required();

    CLI::App* gains = app.add_subcommand("gains", "Change the controller's gains")->fallthrough()->require_subcommand(1, 1);
    gains->add_subcommand("set", gains_set_help())
        ->fallthrough()
        ->callback([&] {
            words = {"gains", "set"};
            words.insert(words.end(), pairs.begin(), pairs.end());
        })
        ->add_option("KEY=VALUE", pairs, "KEY=VALUE pairs with the gains file's keys")
        ->required();
    gains->add_subcommand("load", "Load a gains file (YAML), validated like the config")
        ->fallthrough()
        // The daemon's working directory is not the caller's: a relative FILE means the caller's.
        ->callback([&] {
            std::error_code ec;
            const auto abs = std::filesystem::absolute(gains_file, ec);
            words = {"gains", "load", ec ? gains_file : abs.lexically_normal().string()};
        })
        ->add_option("FILE", gains_file,
                     "Gains file (relative: to this shell's directory). The service reads it itself and "
                     "cannot see home directories or /tmp: use /etc/suspd/gains/ or /var/lib/suspd/gains/")
        ->required();

    CLI::App* record = app.add_subcommand("record", "Start or stop a recording")->fallthrough()->require_subcommand(1, 1);
    record->add_subcommand("start", "Start recording to FILE, in the daemon's recording.dir (relative, or absolute inside it)")
        ->fallthrough()
        ->callback([&] { words = {"record", "start", record_file}; })
        ->add_option("FILE", record_file, "Recording file")
        ->required();
    record->add_subcommand("stop", "Stop the recording")->fallthrough()->callback([&] { words = {"record", "stop"}; });
}

// Sends the request and prints the reply; the exit code says how it went.
int send(const Args& a, const nlohmann::json& request) {
    suspd::daemon::Reply reply;
    try {
        suspd::daemon::ControlClient client(a.socket_path, std::chrono::milliseconds(a.timeout_ms));
        reply = suspd::daemon::parse_reply(client.request(suspd::daemon::encode_request(request)));
    } catch (const std::exception& e) {
        std::cerr << "suspctl: " << e.what() << "\n";
        return kExitTrouble;
    }
    if (!reply.ok) {
        std::cerr << "suspctl: " << request.value("cmd", std::string("request")) << " refused: " << reply.error << "\n";
        return kExitRefused;
    }
    if (reply.data.is_null()) {
        std::cout << "ok\n";
    } else if (reply.data.is_string()) {
        std::cout << reply.data.get<std::string>() << "\n";
    } else {
        std::cout << pretty(reply.data) << "\n";
    }
    return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"suspctl: query and command the running suspd over its control socket"};
    Args a;
    app.add_option("--socket", a.socket_path, "Control socket of the daemon")
        ->envname("SUSPD_SOCKET")
        ->capture_default_str();
    app.add_option("--timeout", a.timeout_ms, "Milliseconds to wait for the connection and for the reply")
        ->check(CLI::Range(1, 600000))
        ->capture_default_str();
    app.require_subcommand(1, 1);
    add_commands(app, a);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);  // prints help or the error
        return rc == 0 ? kExitOk : kExitTrouble;
    }
    nlohmann::json request;
    try {
        request = suspd::daemon::build_request(a.words);
    } catch (const suspd::daemon::UsageError& e) {
        std::cerr << "suspctl: " << e.what() << "\n";
        return kExitTrouble;
    }
    return send(a, request);
}
