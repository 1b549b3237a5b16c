// The control socket's wire protocol (see control_protocol.hpp).
#include "suspd/protocol/control_protocol.hpp"

#include <exception>
#include <initializer_list>
#include <map>
#include <string_view>

namespace suspd::daemon {
namespace {

using nlohmann::json;

constexpr const char* kCommandList =
    "status, arm, disarm, reset, controller, gains_set, gains_load, record_start, record_stop, "
    "experiment_start, experiment_stop, subscribe";
constexpr const char* kUsageList =
    "status, arm, disarm, reset, controller NAME, gains set KEY=VALUE..., gains load FILE, "
    "record start FILE, record stop, experiment start FILE, experiment stop, watch";

// Longest experiment file the daemon is asked to open (PATH_MAX on Linux, with its NUL).
constexpr std::size_t kMaxPathBytes = 4095;
// Longest "via" a relaying client may add to its origin.
constexpr std::size_t kMaxViaBytes = 200;

// The requests that change something: the ones a relay (the web page's process) may say
// it relays, so the recorded origin names who really asked.
bool takes_via(std::string_view cmd) {
    for (std::string_view c : {"arm", "disarm", "reset", "controller", "gains_set", "gains_load", "record_start",
                               "record_stop", "experiment_start", "experiment_stop"})
        if (cmd == c) return true;
    return false;
}

// A client's string echoed in a message, quoted and cut to a readable length (on a UTF-8
// character boundary, so the reply stays valid UTF-8).
std::string in_quotes(std::string_view s) {
    constexpr std::size_t kMax = 64;
    if (s.size() <= kMax) return "\"" + std::string(s) + "\"";
    std::size_t n = kMax;
    while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0u) == 0x80u) --n;
    return "\"" + std::string(s.substr(0, n)) + "...\"";
}

Reply refuse(std::string message) {
    Reply r;
    r.ok = false;
    r.error = std::move(message);
    return r;
}

// The fields of one request, checked against what its cmd allows.
class Request {
public:
    Request(const json& j, std::string cmd) : j_(j), cmd_(std::move(cmd)), via_ok_(takes_via(cmd_)) {}

    // The first field not in `allowed` (besides "cmd", and "via" where it may be), as an
    // error; empty if none.
    std::string unexpected(std::initializer_list<std::string_view> allowed) const {
        for (const auto& item : j_.items()) {
            const std::string& key = item.key();
            if (key == "cmd" || (key == "via" && via_ok_)) continue;
            bool ok = false;
            for (std::string_view a : allowed) ok = ok || key == a;
            if (!ok) return "unexpected field " + in_quotes(key) + " for cmd " + in_quotes(cmd_);
        }
        return {};
    }

    // A required non-empty string field; on failure `error` says why.
    std::string text(const char* field, std::string& error) const {
        const auto it = j_.find(field);
        if (it == j_.end()) {
            error = "missing field " + in_quotes(field) + " for cmd " + in_quotes(cmd_);
            return {};
        }
        if (!it->is_string()) {
            error = "field " + in_quotes(field) + " of cmd " + in_quotes(cmd_) + " must be a string, got " +
                    it->type_name();
            return {};
        }
        std::string value = it->get<std::string>();
        if (value.empty()) error = "field " + in_quotes(field) + " of cmd " + in_quotes(cmd_) + " must not be empty";
        return value;
    }

    // A required string field the daemon opens as a file: text() and, since a NUL would cut
    // the name short in open(2) past what was checked, no control characters; no longer
    // than a path can be.
    std::string path(const char* field, std::string& error) const {
        std::string value = text(field, error);
        if (!error.empty()) return value;
        const std::string what = "field " + in_quotes(field) + " of cmd " + in_quotes(cmd_);
        if (value.size() > kMaxPathBytes) {
            error = what + " is " + std::to_string(value.size()) + " bytes long; at most " +
                    std::to_string(kMaxPathBytes) + " allowed";
            return value;
        }
        for (const char c : value) {
            if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
                error = what + " must not contain control characters";
                break;
            }
        }
        return value;
    }

    // "via", when given: `from` with " via <text>" appended. 1..200 bytes, no control
    // characters (it is written into the recording's events and the log).
    Origin origin(const Origin& from, std::string& error) const {
        const auto it = j_.find("via");
        if (!via_ok_ || it == j_.end()) return from;
        const std::string what = "field \"via\" of cmd " + in_quotes(cmd_);
        if (!it->is_string()) {
            error = what + " must be a string, got " + it->type_name();
            return from;
        }
        const std::string& via = it->get_ref<const std::string&>();
        if (via.empty() || via.size() > kMaxViaBytes) {
            error = what + " must be 1 to " + std::to_string(kMaxViaBytes) + " bytes long, got " +
                    std::to_string(via.size());
            return from;
        }
        for (const char c : via) {
            if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
                error = what + " must not contain control characters";
                return from;
            }
        }
        return Origin{from.who + " via " + via};
    }

    // "values": an object of key -> string or number (numbers are passed on as JSON writes them).
    std::map<std::string, std::string> values(std::string& error) const {
        std::map<std::string, std::string> kv;
        const auto it = j_.find("values");
        if (it == j_.end()) {
            error = "missing field \"values\" for cmd " + in_quotes(cmd_);
            return kv;
        }
        if (!it->is_object()) {
            error = "field \"values\" of cmd " + in_quotes(cmd_) + " must be an object of key: value, got " +
                    it->type_name();
            return kv;
        }
        if (it->empty()) {
            error = "field \"values\" of cmd " + in_quotes(cmd_) + " must not be empty";
            return kv;
        }
        for (const auto& item : it->items()) {
            const json& v = item.value();
            if (v.is_string()) {
                kv.emplace(item.key(), v.get<std::string>());
            } else if (v.is_number()) {
                kv.emplace(item.key(), v.dump());
            } else {
                error = "field " + in_quotes("values." + item.key()) + " of cmd " + in_quotes(cmd_) +
                        " must be a string or a number, got " + v.type_name();
                return kv;
            }
        }
        return kv;
    }

private:
    const json& j_;
    std::string cmd_;
    bool via_ok_;
};

// Calls the CommandHandler; what it throws becomes a refusal carrying its message, and a
// refusal without a reason gets one, so the client always has something to print.
template <class F>
Reply call(const std::string& cmd, F&& f) {
    Reply r;
    try {
        r = f();
    } catch (const std::exception& e) {
        const std::string what = e.what();
        return refuse(what.empty() ? cmd + " failed (no reason given)" : what);
    } catch (...) {
        return refuse(cmd + " failed: unknown exception");
    }
    if (!r.ok && r.error.empty()) r.error = cmd + " refused (no reason given)";
    return r;
}

Reply dispatch_object(CommandHandler& loop, const json& j, const Origin& caller) {
    const auto cmd_it = j.find("cmd");
    if (cmd_it == j.end()) return refuse("missing field \"cmd\"");
    if (!cmd_it->is_string()) return refuse(std::string("field \"cmd\" must be a string, got ") + cmd_it->type_name());
    const std::string cmd = cmd_it->get<std::string>();
    const Request req(j, cmd);
    std::string error;
    const Origin from = req.origin(caller, error);
    if (!error.empty()) return refuse(error);

    // Commands without arguments.
    using Method = Reply (CommandHandler::*)(const Origin&);
    static const std::map<std::string, Method, std::less<>> plain = {
        {"arm", &CommandHandler::arm},
        {"disarm", &CommandHandler::disarm},
        {"reset", &CommandHandler::reset},
        {"record_stop", &CommandHandler::record_stop},
        {"experiment_stop", &CommandHandler::experiment_stop},
    };
    if (cmd == "status") {
        if (error = req.unexpected({}); !error.empty()) return refuse(error);
        return call(cmd, [&] { return loop.status(); });
    }
    if (const auto it = plain.find(cmd); it != plain.end()) {
        if (error = req.unexpected({}); !error.empty()) return refuse(error);
        return call(cmd, [&] { return (loop.*(it->second))(from); });
    }
    if (cmd == "subscribe") {
        // The control socket's server answers a subscribe itself when it has a stream.
        if (error = req.unexpected({}); !error.empty()) return refuse(error);
        return refuse(kNoTelemetry);
    }
    if (cmd == "controller") {
        if (error = req.unexpected({"name"}); !error.empty()) return refuse(error);
        const std::string name = req.text("name", error);
        if (!error.empty()) return refuse(error);
        return call(cmd, [&] { return loop.controller(name, from); });
    }
    if (cmd == "gains_set") {
        if (error = req.unexpected({"values"}); !error.empty()) return refuse(error);
        const auto kv = req.values(error);
        if (!error.empty()) return refuse(error);
        return call(cmd, [&] { return loop.gains_set(kv, from); });
    }
    if (cmd == "gains_load" || cmd == "record_start") {
        if (error = req.unexpected({"file"}); !error.empty()) return refuse(error);
        const std::string file = req.text("file", error);
        if (!error.empty()) return refuse(error);
        if (cmd == "gains_load") return call(cmd, [&] { return loop.gains_load(file, from); });
        return call(cmd, [&] { return loop.record_start(file, from); });
    }
    if (cmd == "experiment_start") {
        if (error = req.unexpected({"file"}); !error.empty()) return refuse(error);
        const std::string file = req.path("file", error);
        if (!error.empty()) return refuse(error);
        return call(cmd, [&] { return loop.experiment_start(file, from); });
    }
    return refuse("unknown cmd " + in_quotes(cmd) + " (expected one of: " + kCommandList + ")");
}

std::string one_line(const json& j) {
    // error_handler_t::replace: invalid UTF-8 becomes U+FFFD instead of a type_error throw.
    return j.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
}

}  // namespace

Reply check_subscribe(const std::string& line) {
    std::string_view text(line);
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    const json j = json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return refuse("a subscribe request must be a JSON object");
    const auto it = j.find("cmd");
    if (it == j.end() || !it->is_string() || it->get_ref<const std::string&>() != "subscribe")
        return refuse("not a subscribe request");
    if (const std::string error = Request(j, "subscribe").unexpected({}); !error.empty()) return refuse(error);
    return Reply{};
}

Reply dispatch(CommandHandler& loop, const std::string& line, const Origin& from) {
    std::string_view text(line);
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);  // tolerate CRLF (nc, socat)
    if (text.find_first_not_of(" \t") == std::string_view::npos)
        return refuse("empty request: expected one JSON object per line, e.g. {\"cmd\":\"status\"}");
    try {
        const json j = json::parse(text);
        if (!j.is_object()) return refuse(std::string("request must be a JSON object, got ") + j.type_name());
        return dispatch_object(loop, j, from);
    } catch (const json::parse_error& e) {
        return refuse("malformed JSON at byte " + std::to_string(e.byte) +
                      ": expected one JSON object per line, e.g. {\"cmd\":\"status\"}");
    } catch (const std::bad_alloc&) {
        throw;
    } catch (const std::exception& e) {
        // Defensive: a json accessor misused above must refuse the request, not end the server.
        return refuse(std::string("internal error: ") + e.what());
    }
}

std::string encode_reply(const Reply& reply) {
    json j = json::object();
    j["ok"] = reply.ok;
    if (reply.ok) {
        j["data"] = reply.data;
    } else {
        j["error"] = reply.error;
    }
    return one_line(j);
}

nlohmann::json build_request(const std::vector<std::string>& words) {
    if (words.empty()) throw UsageError(std::string("no command given (expected ") + kUsageList + ")");
    const std::string& w0 = words[0];
    const std::size_t nargs = words.size() - 1;
    auto no_args = [&](const std::string& what) {
        if (nargs != 0) throw UsageError(in_quotes(what) + " takes no arguments");
    };
    auto one_file = [&](const std::string& what) -> const std::string& {
        if (words.size() != 3 || words[2].empty()) throw UsageError(in_quotes(what) + " needs exactly one FILE");
        return words[2];
    };

    if (w0 == "status" || w0 == "arm" || w0 == "disarm" || w0 == "reset") {
        no_args(w0);
        return json{{"cmd", w0}};
    }
    if (w0 == "watch") {  // the telemetry stream (suspctl prints its lines)
        no_args(w0);
        return json{{"cmd", "subscribe"}};
    }
    if (w0 == "controller") {
        if (nargs != 1 || words[1].empty())
            throw UsageError("\"controller\" needs exactly one NAME (passive, smc, smc-ndob)");
        return json{{"cmd", "controller"}, {"name", words[1]}};
    }
    if (w0 == "gains") {
        const std::string sub = nargs >= 1 ? words[1] : std::string();
        if (sub == "set") {
            if (nargs < 2) throw UsageError("\"gains set\" needs at least one KEY=VALUE");
            json values = json::object();
            for (std::size_t i = 2; i < words.size(); ++i) {
                const std::string& kv = words[i];
                const std::size_t eq = kv.find('=');
                if (eq == std::string::npos || eq == 0)
                    throw UsageError("\"gains set\": " + in_quotes(kv) + " is not KEY=VALUE");
                if (eq + 1 == kv.size()) throw UsageError("\"gains set\": " + in_quotes(kv) + " has no value");
                const std::string key = kv.substr(0, eq);
                if (values.contains(key)) throw UsageError("\"gains set\": key " + in_quotes(key) + " given twice");
                values[key] = kv.substr(eq + 1);
            }
            return json{{"cmd", "gains_set"}, {"values", values}};
        }
        if (sub == "load") return json{{"cmd", "gains_load"}, {"file", one_file("gains load")}};
        throw UsageError("\"gains\" needs \"set KEY=VALUE...\" or \"load FILE\"");
    }
    if (w0 == "record") {
        const std::string sub = nargs >= 1 ? words[1] : std::string();
        if (sub == "start") return json{{"cmd", "record_start"}, {"file", one_file("record start")}};
        if (sub == "stop") {
            if (nargs != 1) throw UsageError("\"record stop\" takes no arguments");
            return json{{"cmd", "record_stop"}};
        }
        throw UsageError("\"record\" needs \"start FILE\" or \"stop\"");
    }
    if (w0 == "experiment") {
        const std::string sub = nargs >= 1 ? words[1] : std::string();
        if (sub == "start") return json{{"cmd", "experiment_start"}, {"file", one_file("experiment start")}};
        if (sub == "stop") {
            if (nargs != 1) throw UsageError("\"experiment stop\" takes no arguments");
            return json{{"cmd", "experiment_stop"}};
        }
        throw UsageError("\"experiment\" needs \"start FILE\" or \"stop\"");
    }
    throw UsageError("unknown command " + in_quotes(w0) + " (expected " + kUsageList + ")");
}

std::string encode_request(const nlohmann::json& request) { return one_line(request); }

Reply parse_reply(const std::string& line) {
    const json j = json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) throw std::runtime_error("the server's reply is not a JSON object");
    const auto ok = j.find("ok");
    if (ok == j.end() || !ok->is_boolean()) throw std::runtime_error("the server's reply has no boolean \"ok\"");
    Reply r;
    r.ok = ok->get<bool>();
    if (r.ok) {
        r.data = j.value("data", json(nullptr));
    } else {
        const auto err = j.find("error");
        if (err == j.end() || !err->is_string())
            throw std::runtime_error("the server's refusal has no string \"error\"");
        r.error = err->get<std::string>();
    }
    return r;
}

RequestLane request_lane(const std::string& line) noexcept {
    try {
        const json j = json::parse(line, nullptr, false);
        if (!j.is_object()) return RequestLane::Immediate;  // refused at once by dispatch
        const auto it = j.find("cmd");
        if (it == j.end() || !it->is_string()) return RequestLane::Immediate;
        const std::string& cmd = it->get_ref<const std::string&>();
        // Stopping an experiment brings the road home: it goes first, as a disarm does.
        if (cmd == "disarm" || cmd == "experiment_stop") return RequestLane::LoopUrgent;
        if (cmd == "arm" || cmd == "reset" || cmd == "controller" || cmd == "gains_set") return RequestLane::Loop;
        if (cmd == "subscribe") return RequestLane::Subscribe;
        // An experiment's start reads its file (and a gains file) and opens a recording.
        if (cmd == "gains_load" || cmd == "record_start" || cmd == "record_stop" || cmd == "experiment_start")
            return RequestLane::Files;
        return RequestLane::Immediate;  // status, and unknown commands (refused at once)
    } catch (...) {
        return RequestLane::Immediate;
    }
}

}  // namespace suspd::daemon
