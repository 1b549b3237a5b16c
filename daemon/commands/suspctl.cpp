// suspctl: the operator's client for the running suspd, over its control socket.
//
//   suspctl [--socket PATH] [--timeout MS] status | arm | disarm | reset | controller NAME
//           | gains set KEY=VALUE... | gains load FILE | record start FILE | record stop
//           | experiment start FILE | experiment stop | watch [--count N]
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
    std::string name, gains_file, record_file, experiment_file;
    std::vector<std::string> pairs;
    long watch_count = 0;  // watch: lines to print (0: until interrupted)
};

// The daemon's working directory is not the caller's: a relative FILE means the caller's.
std::string absolute_path(const std::string& file) {
    std::error_code ec;
    const auto abs = std::filesystem::absolute(file, ec);
    return ec ? file : abs.lexically_normal().string();
}

// An experiment is a NAME of config/experiments (no '/', no .yaml/.yml: the daemon resolves
// it, as config::resolve_experiment does) or a path, made absolute here.
std::string experiment_argument(const std::string& file) {
    const std::string ext = std::filesystem::path(file).extension().string();
    if (file.find('/') == std::string::npos && ext != ".yaml" && ext != ".yml") return file;
    return absolute_path(file);
}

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
            {"status", "Print state, tick, gains, latency, overruns, drops, last fault and the experiment as JSON "
                       "(a running or ended experiment also in a line on stderr)"},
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
        ->callback([&] { words = {"gains", "load", absolute_path(gains_file)}; })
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

    CLI::App* exp = app.add_subcommand("experiment", "Run an experiment in the daemon's loop, or stop it")
                        ->fallthrough()
                        ->require_subcommand(1, 1);
    exp->add_subcommand("start",
                        "Run an experiment (its road, the controllers in turn, recorded, then the report); "
                        "`status` shows its segment and progress")
        ->fallthrough()
        ->callback([&a, &words] { words = {"experiment", "start", experiment_argument(a.experiment_file)}; })
        ->add_option("FILE", a.experiment_file,
                     "NAME of config/experiments (e.g. paper-exp-bump) or a YAML file (relative: to this "
                     "shell's directory; the service must be able to read it)")
        ->required();
    exp->add_subcommand("stop", "Stop the experiment: the road ramps home, the valve goes safe")
        ->fallthrough()
        ->callback([&] { words = {"experiment", "stop"}; });

    app.add_subcommand("watch",
                       "Print the live telemetry, one JSON line each: frames (min/max traces, the segment's "
                       "metrics) at 20 Hz, stats once a second, gap lines where lines were lost")
        ->fallthrough()
        ->callback([&] { words = {"watch"}; })
        ->add_option("--count", a.watch_count, "Stop after this many lines (0: until interrupted)")
        ->check(CLI::Range(0L, 1000000000L));
}

// A field of an object, null when absent (what the daemon sends is read, never trusted to
// have a type: a surprise prints as "?", it does not throw).
const nlohmann::json& field(const nlohmann::json& j, const char* key) {
    static const nlohmann::json none;
    if (!j.is_object()) return none;
    const auto it = j.find(key);
    return it == j.end() ? none : *it;
}

std::string percent(const nlohmann::json& j) {
    if (!j.is_number()) return "?%";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f%%", 100.0 * j.get<double>());
    return buf;
}

std::string text_of(const nlohmann::json& j, const char* key) {
    const nlohmann::json& v = field(j, key);
    if (v.is_null()) return "?";
    return v.is_string() ? v.get<std::string>() : v.dump();
}

// status: the experiment in a line for people (the JSON on stdout stays as the daemon sent
// it, for scripts). Empty when none has run.
std::string experiment_summary(const nlohmann::json& data) {
    const nlohmann::json& e = field(data, "experiment");
    const nlohmann::json& end = field(e, "end");
    const bool active = field(e, "active") == true;
    if (!active && !end.is_object()) return {};
    std::string s = "experiment " + text_of(e, "name");
    if (active)
        return s + ": segment " + text_of(e, "segment") + "/" + text_of(e, "segments") + ", rep " + text_of(e, "rep") +
               ", " + text_of(e, "controller") + ", " + text_of(e, "phase") + " " + percent(field(e, "phase_progress")) +
               "; progress " + percent(field(e, "progress"));
    const std::string reason = text_of(end, "reason");
    s += " ended: " + reason;
    if (const nlohmann::json& f = field(end, "fault"); f.is_string()) s += " (" + f.get<std::string>() + ")";
    if (reason != "done") s += " at segment " + text_of(end, "segment");  // where it stopped short
    const nlohmann::json& r = field(e, "report");
    if (r.is_object()) {
        const std::string state = text_of(r, "state");
        s += "; report " + state;
        if (state == "failed") s += ": " + text_of(r, "error");
        if (const nlohmann::json& files = field(r, "files"); state == "done" && files.is_array())
            for (const auto& f : files)
                if (f.is_string()) s += "\n  " + f.get<std::string>();
    }
    return s;
}

// watch: subscribes and prints the stream's lines as they come (each flushed, for a pipe).
int watch(const Args& a, const nlohmann::json& request) {
    try {
        suspd::daemon::ControlClient client(a.socket_path, std::chrono::milliseconds(a.timeout_ms));
        const suspd::daemon::Reply reply =
            suspd::daemon::parse_reply(client.request(suspd::daemon::encode_request(request)));
        if (!reply.ok) {
            std::cerr << "suspctl: watch refused: " << reply.error << "\n";
            return kExitRefused;
        }
        for (long n = 0; a.watch_count == 0 || n < a.watch_count; ++n) std::cout << client.read_line() << std::endl;
    } catch (const std::exception& e) {
        std::cerr << "suspctl: " << e.what() << "\n";
        return kExitTrouble;
    }
    return kExitOk;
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
    if (request.value("cmd", std::string()) == "status")
        if (const std::string line = experiment_summary(reply.data); !line.empty()) std::cerr << line << "\n";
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
    if (request.value("cmd", std::string()) == "subscribe") return watch(a, request);
    return send(a, request);
}
