// The control socket's wire protocol: one request = one line of JSON, one reply = one
// line of JSON. Both ends live here so that suspctl and the server cannot disagree.
//
//   requests  {"cmd":"status"} {"cmd":"arm"} {"cmd":"disarm"} {"cmd":"reset"}
//             {"cmd":"controller","name":"smc"}
//             {"cmd":"gains_set","values":{"lambda":"12","eta":"15"}}
//             {"cmd":"gains_load","file":"/path"}
//             {"cmd":"record_start","file":"/path"} {"cmd":"record_stop"}
//             {"cmd":"experiment_start","file":"NAME or /path"} {"cmd":"experiment_stop"}
//             {"cmd":"subscribe"}
//   replies   {"ok":true,"data":...}  or  {"ok":false,"error":"..."}
//
// Every request that changes something (all but status and subscribe) may carry
// "via":"<text>" (1..200 bytes, no control characters): a relay such as `suspd web` names
// whom it relays for, and the recorded origin reads "uid 998 pid 4242 via web 127.0.0.1:5123".
// suspctl never sends it.
//
// subscribe: the reply {"ok":true,"data":{"stream":"telemetry","rate_hz":..,"points_hz":..,
// "frame_hz":..}} is followed by the live telemetry, one JSON object per '\n'-terminated line
// (telemetry_encoder.hpp in the service room): {"kind":"frame",...} at frame_hz,
// {"kind":"stats",...} once a second, and {"kind":"gap","lines":N} where N lines were lost
// to this subscriber (it fell behind). The connection then takes no more requests: what the
// client sends is read and discarded. A subscriber that reads nothing for the client timeout
// is disconnected.
//
// Unknown fields are refused (a typo must not be silently ignored). File paths travel
// verbatim: the daemon decides what a relative path is relative to. An experiment's file
// (a name or a path the daemon opens) is refused when it holds control characters or is
// longer than a path can be.
//
// \note None of this is real-time: it parses and allocates. It runs on the socket's
// server thread and in suspctl.
#pragma once
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "suspd/protocol/command_handler.hpp"

namespace suspd::daemon {

// ---- Server side

// Parses one request line (without its '\n'; a trailing '\r' is tolerated), validates it
// and calls the matching CommandHandler method. Every failure becomes ok:false with a message
// naming what was wrong: malformed JSON, not an object, missing/unknown "cmd", a missing,
// wrongly typed or unexpected field. An exception thrown by the CommandHandler becomes ok:false
// carrying its what(). Never throws (short of std::bad_alloc while building the reply).
Reply dispatch(CommandHandler& loop, const std::string& line, const Origin& from = Origin{});
// Which queue a request line belongs on (the server answers status at once, keeps file
// work apart from the loop commands, and puts disarm first). Never throws.
// Subscribe: the server streams to the client itself (dispatch only refuses it, for want of
// a stream: kNoTelemetry).
enum class RequestLane { Immediate, Loop, LoopUrgent, Files, Subscribe };
RequestLane request_lane(const std::string& line) noexcept;

// A subscribe request line checked: ok (data null), or why it is refused (a field it may
// not have). Never throws (short of std::bad_alloc).
Reply check_subscribe(const std::string& line);
inline constexpr const char* kNoTelemetry = "telemetry is not available here";

// The reply as one line of JSON, '\n'-terminated. Invalid UTF-8 in strings is replaced
// (U+FFFD) rather than thrown on, so an echoed garbage byte cannot kill the server.
std::string encode_reply(const Reply& reply);

// ---- Client side

// The command words of suspctl were not a valid request.
class UsageError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

// The request for suspctl's command words, e.g. {"gains","set","lambda=12","eta=15"} or
// {"record","start","run1.rec"} or {"experiment","start","paper-exp-bump"}. Throws
// UsageError naming what is wrong.
nlohmann::json build_request(const std::vector<std::string>& words);

// The request as one line of JSON, '\n'-terminated.
std::string encode_request(const nlohmann::json& request);

// Parses a reply line from the server. Throws std::runtime_error if it is not a reply
// (not JSON, no boolean "ok", ok:false without a string "error").
Reply parse_reply(const std::string& line);

// Longest request line the server reads (bytes, without the '\n').
inline constexpr std::size_t kMaxRequestBytes = 64 * 1024;

}  // namespace suspd::daemon
