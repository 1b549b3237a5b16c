// The control protocol without a socket: dispatch() for every command and every kind of
// bad request (each message checked word for word), the reply encoding, and the client's
// request builder (suspctl's words -> JSON), round-tripped through dispatch().
//
// nlohmann's parse_error::byte, used in the "malformed JSON" messages, is the 1-based
// position of the character the parser stopped at (the end of input counts as size + 1).
#include <catch2/catch.hpp>

#include "fake_loop.hpp"
#include "suspd/protocol/control_protocol.hpp"

using nlohmann::json;
using suspd::daemon::build_request;
using suspd::daemon::dispatch;
using suspd::daemon::encode_reply;
using suspd::daemon::encode_request;
using suspd::daemon::Origin;
using suspd::daemon::parse_reply;
using suspd::daemon::Reply;
using suspd::daemon::request_lane;
using suspd::daemon::RequestLane;
using suspd::daemon::UsageError;
using suspd::test::FakeLoop;
using Calls = std::vector<std::string>;

namespace {

// The refusal dispatch() gives for `line`, checking the loop was not called.
std::string refusal(const std::string& line) {
    FakeLoop loop;
    const Reply r = dispatch(loop, line);
    CHECK_FALSE(r.ok);
    CHECK(r.data.is_null());
    CHECK(loop.calls().empty());
    return r.error;
}

std::string usage_error(const std::vector<std::string>& words) {
    try {
        build_request(words);
    } catch (const UsageError& e) {
        return e.what();
    }
    FAIL("no UsageError");
    return {};
}

}  // namespace

TEST_CASE("dispatch calls the matching CommandHandler method for every command", "[socket][protocol]") {
    FakeLoop loop;
    SECTION("status returns the loop's status object") {
        const Reply r = dispatch(loop, R"({"cmd":"status"})");
        REQUIRE(r.ok);
        CHECK(r.data == FakeLoop::status_data());
        CHECK(loop.calls() == Calls{"status"});
    }
    SECTION("commands without arguments") {
        for (const char* cmd : {"arm", "disarm", "reset", "record_stop", "experiment_stop"}) {
            const Reply r = dispatch(loop, json{{"cmd", cmd}}.dump());
            CHECK(r.ok);
            CHECK(r.error.empty());
        }
        CHECK(loop.calls() == Calls{"arm", "disarm", "reset", "record_stop", "experiment_stop"});
    }
    SECTION("experiment_start passes the name or path verbatim, and the origin") {
        loop.answer("experiment_start", Reply{true, "", json{{"name", "paper-exp-bump"}, {"tick", 7}}});
        const Reply r = dispatch(loop, R"({"cmd":"experiment_start","file":"paper-exp-bump"})", Origin{"uid 1000 pid 42"});
        REQUIRE(r.ok);
        CHECK(r.data == json{{"name", "paper-exp-bump"}, {"tick", 7}});
        REQUIRE(dispatch(loop, R"({"cmd":"experiment_start","file":"/srv/exp/my run.yaml"})").ok);
        CHECK(loop.calls() == Calls{"experiment_start paper-exp-bump", "experiment_start /srv/exp/my run.yaml"});
    }
    SECTION("controller passes the name") {
        REQUIRE(dispatch(loop, R"({"cmd":"controller","name":"smc"})").ok);
        CHECK(loop.calls() == Calls{"controller smc"});
    }
    SECTION("gains_set passes every key; numbers arrive as JSON writes them") {
        // 15 is an integer -> "15"; 0.5 is exact in binary and its shortest form is "0.5".
        loop.answer("gains_set", Reply{true, "", json{{"tick", 42}}});
        const Reply r = dispatch(loop, R"({"cmd":"gains_set","values":{"lambda":"12","eta":15,"v1":0.5}})");
        REQUIRE(r.ok);
        CHECK(r.data == json{{"tick", 42}});
        CHECK(loop.calls() == Calls{"gains_set eta=15 lambda=12 v1=0.5"});
    }
    SECTION("gains_load and record_start pass the file verbatim") {
        REQUIRE(dispatch(loop, R"({"cmd":"gains_load","file":"/etc/suspd/gains/paper.yaml"})").ok);
        REQUIRE(dispatch(loop, R"({"cmd":"record_start","file":"run 1.rec"})").ok);
        CHECK(loop.calls() == Calls{"gains_load /etc/suspd/gains/paper.yaml", "record_start run 1.rec"});
    }
    SECTION("a CRLF line end and surrounding blanks are accepted") {
        REQUIRE(dispatch(loop, "  {\"cmd\":\"arm\"}  \r").ok);
        CHECK(loop.calls() == Calls{"arm"});
    }
}

TEST_CASE("dispatch passes on the loop's refusals and turns its exceptions into refusals", "[socket][protocol]") {
    FakeLoop loop;
    SECTION("a refusal keeps the loop's reason") {
        loop.answer("controller", Reply{false, "controller can change only while IDLE (state ARMED)", nullptr});
        const Reply r = dispatch(loop, R"({"cmd":"controller","name":"passive"})");
        CHECK_FALSE(r.ok);
        CHECK(r.error == "controller can change only while IDLE (state ARMED)");
    }
    SECTION("a refusal without a reason gets one") {
        loop.answer("arm", Reply{false, "", nullptr});
        CHECK(dispatch(loop, R"({"cmd":"arm"})").error == "arm refused (no reason given)");
    }
    SECTION("a std::exception becomes ok:false with its message") {
        loop.throw_on("gains_load", "gains file /x.yaml:3:8: key lambda: 0 is out of range [0.1, 1000]");
        const Reply r = dispatch(loop, R"({"cmd":"gains_load","file":"/x.yaml"})");
        CHECK_FALSE(r.ok);
        CHECK(r.error == "gains file /x.yaml:3:8: key lambda: 0 is out of range [0.1, 1000]");
    }
    SECTION("anything else thrown is named by the command") {
        loop.throw_on("reset", "");  // throws an int
        const Reply r = dispatch(loop, R"({"cmd":"reset"})");
        CHECK_FALSE(r.ok);
        CHECK(r.error == "reset failed: unknown exception");
    }
    CHECK(loop.calls().size() == 1);
}

TEST_CASE("dispatch refuses malformed requests with a message naming what is wrong", "[socket][protocol]") {
    const std::string eg = ": expected one JSON object per line, e.g. {\"cmd\":\"status\"}";
    SECTION("not JSON") {
        CHECK(refusal("not json") == "malformed JSON at byte 2" + eg);  // "no" cannot start null
        CHECK(refusal(R"({"cmd":)") == "malformed JSON at byte 8" + eg);  // 7 bytes, then the end
        CHECK(refusal(R"({"cmd":"arm"} x)") == "malformed JSON at byte 15" + eg);  // trailing 'x' is byte 15
        CHECK(refusal("\xff\xfe\x01") == "malformed JSON at byte 1" + eg);
        CHECK(refusal("{\"cmd\":\"\xff\"}") == "malformed JSON at byte 9" + eg);  // ill-formed UTF-8 at byte 9
        CHECK(refusal(std::string("\0\x01zz", 4)) == "malformed JSON at byte 1" + eg);
    }
    SECTION("empty") {
        CHECK(refusal("") == "empty request" + eg);
        CHECK(refusal(" \t\r") == "empty request" + eg);
    }
    SECTION("not an object, or no usable cmd") {
        CHECK(refusal("[1,2]") == "request must be a JSON object, got array");
        CHECK(refusal("\"status\"") == "request must be a JSON object, got string");
        CHECK(refusal("{}") == "missing field \"cmd\"");
        CHECK(refusal(R"({"cmd":5})") == "field \"cmd\" must be a string, got number");
        CHECK(refusal(R"({"cmd":null})") == "field \"cmd\" must be a string, got null");
        CHECK(refusal(R"({"cmd":"fly"})") ==
              "unknown cmd \"fly\" (expected one of: status, arm, disarm, reset, controller, gains_set, "
              "gains_load, record_start, record_stop, experiment_start, experiment_stop, subscribe)");
    }
    SECTION("an echoed name is cut to 64 bytes") {
        const std::string msg = refusal(json{{"cmd", std::string(100, 'x')}}.dump());
        CHECK(msg.rfind("unknown cmd \"" + std::string(64, 'x') + "...\" (expected", 0) == 0);
    }
    SECTION("unexpected fields") {
        CHECK(refusal(R"({"cmd":"arm","force":true})") == "unexpected field \"force\" for cmd \"arm\"");
        CHECK(refusal(R"({"cmd":"controller","name":"smc","now":1})") ==
              "unexpected field \"now\" for cmd \"controller\"");
        CHECK(refusal(R"({"cmd":"record_start","file":"a","path":"b"})") ==
              "unexpected field \"path\" for cmd \"record_start\"");
    }
    SECTION("controller: name missing, mistyped or empty") {
        CHECK(refusal(R"({"cmd":"controller"})") == "missing field \"name\" for cmd \"controller\"");
        CHECK(refusal(R"({"cmd":"controller","name":3})") ==
              "field \"name\" of cmd \"controller\" must be a string, got number");
        CHECK(refusal(R"({"cmd":"controller","name":""})") == "field \"name\" of cmd \"controller\" must not be empty");
    }
    SECTION("gains_set: values missing, mistyped, empty, or holding a non-scalar") {
        CHECK(refusal(R"({"cmd":"gains_set"})") == "missing field \"values\" for cmd \"gains_set\"");
        CHECK(refusal(R"({"cmd":"gains_set","values":["lambda=12"]})") ==
              "field \"values\" of cmd \"gains_set\" must be an object of key: value, got array");
        CHECK(refusal(R"({"cmd":"gains_set","values":{}})") == "field \"values\" of cmd \"gains_set\" must not be empty");
        CHECK(refusal(R"({"cmd":"gains_set","values":{"lambda":"12","eta":null}})") ==
              "field \"values.eta\" of cmd \"gains_set\" must be a string or a number, got null");
        CHECK(refusal(R"({"cmd":"gains_set","values":{"lambda":[12]}})") ==
              "field \"values.lambda\" of cmd \"gains_set\" must be a string or a number, got array");
    }
    SECTION("gains_load / record_start: file missing, mistyped or empty") {
        CHECK(refusal(R"({"cmd":"gains_load"})") == "missing field \"file\" for cmd \"gains_load\"");
        CHECK(refusal(R"({"cmd":"gains_load","file":{"a":1}})") ==
              "field \"file\" of cmd \"gains_load\" must be a string, got object");
        CHECK(refusal(R"({"cmd":"record_start","file":false})") ==
              "field \"file\" of cmd \"record_start\" must be a string, got boolean");
        CHECK(refusal(R"({"cmd":"record_start","file":""})") == "field \"file\" of cmd \"record_start\" must not be empty");
    }
    SECTION("experiment_start: file missing, mistyped, empty, with control characters, too long") {
        CHECK(refusal(R"({"cmd":"experiment_start"})") == "missing field \"file\" for cmd \"experiment_start\"");
        CHECK(refusal(R"({"cmd":"experiment_start","file":["a"]})") ==
              "field \"file\" of cmd \"experiment_start\" must be a string, got array");
        CHECK(refusal(R"({"cmd":"experiment_start","file":null})") ==
              "field \"file\" of cmd \"experiment_start\" must be a string, got null");
        CHECK(refusal(R"({"cmd":"experiment_start","file":""})") ==
              "field \"file\" of cmd \"experiment_start\" must not be empty");
        // A NUL would cut the path short in open(2), past what the daemon checked.
        const std::string control = "field \"file\" of cmd \"experiment_start\" must not contain control characters";
        CHECK(refusal(R"({"cmd":"experiment_start","file":"a\u0000/etc/passwd"})") == control);
        CHECK(refusal(R"({"cmd":"experiment_start","file":"a\nb"})") == control);
        CHECK(refusal(R"({"cmd":"experiment_start","file":"a\u007fb"})") == control);
        CHECK(refusal(json{{"cmd", "experiment_start"}, {"file", std::string(4096, 'x')}}.dump()) ==
              "field \"file\" of cmd \"experiment_start\" is 4096 bytes long; at most 4095 allowed");
        CHECK(refusal(R"({"cmd":"experiment_start","file":"a","controller":"smc"})") ==
              "unexpected field \"controller\" for cmd \"experiment_start\"");
        CHECK(refusal(R"({"cmd":"experiment_stop","now":true})") == "unexpected field \"now\" for cmd \"experiment_stop\"");
    }
    SECTION("experiment_start: the longest path allowed, and UTF-8, pass") {
        FakeLoop loop;
        CHECK(dispatch(loop, json{{"cmd", "experiment_start"}, {"file", std::string(4095, 'x')}}.dump()).ok);
        CHECK(dispatch(loop, R"({"cmd":"experiment_start","file":"/srv/Prüfstand/exp.yaml"})").ok);
        CHECK(loop.calls().size() == 2);
    }
}

namespace {
// A handler that knows nothing of experiments: the interface's defaults answer for it.
class NoExperiments final : public suspd::daemon::CommandHandler {
public:
    Reply status() override { return {}; }
    Reply arm(const Origin&) override { return {}; }
    Reply disarm(const Origin&) override { return {}; }
    Reply reset(const Origin&) override { return {}; }
    Reply controller(const std::string&, const Origin&) override { return {}; }
    Reply gains_set(const std::map<std::string, std::string>&, const Origin&) override { return {}; }
    Reply gains_load(const std::string&, const Origin&) override { return {}; }
    Reply record_start(const std::string&, const Origin&) override { return {}; }
    Reply record_stop(const Origin&) override { return {}; }
};
}  // namespace

TEST_CASE("a handler without experiments refuses them by default", "[socket][protocol]") {
    NoExperiments h;
    const Reply start = dispatch(h, R"({"cmd":"experiment_start","file":"paper-exp-bump"})");
    CHECK_FALSE(start.ok);
    CHECK(start.error == "experiments are not supported here");
    const Reply stop = dispatch(h, R"({"cmd":"experiment_stop"})");
    CHECK_FALSE(stop.ok);
    CHECK(stop.error == "experiments are not supported here");
}

TEST_CASE("each request goes to its lane", "[socket][protocol]") {
    CHECK(request_lane(R"({"cmd":"status"})") == RequestLane::Immediate);
    CHECK(request_lane(R"({"cmd":"disarm"})") == RequestLane::LoopUrgent);
    // Stopping an experiment brings the road home: as urgent as a disarm.
    CHECK(request_lane(R"({"cmd":"experiment_stop"})") == RequestLane::LoopUrgent);
    CHECK(request_lane(R"({"cmd":"arm"})") == RequestLane::Loop);
    CHECK(request_lane(R"({"cmd":"gains_set","values":{"eta":1}})") == RequestLane::Loop);
    // Starting one reads files and opens a recording.
    CHECK(request_lane(R"({"cmd":"experiment_start","file":"x"})") == RequestLane::Files);
    CHECK(request_lane(R"({"cmd":"record_start","file":"x"})") == RequestLane::Files);
    CHECK(request_lane(R"({"cmd":"experiment"})") == RequestLane::Immediate);  // unknown: refused at once
    CHECK(request_lane("not json") == RequestLane::Immediate);
}

TEST_CASE("a relay's \"via\" is appended to the origin of every state-changing request", "[socket][protocol]") {
    const Origin peer{"uid 998 pid 4242"};
    const std::vector<std::string> lines = {
        R"({"cmd":"arm","via":"web 127.0.0.1:51234"})",
        R"({"cmd":"disarm","via":"web 127.0.0.1:51234"})",
        R"({"cmd":"reset","via":"web 127.0.0.1:51234"})",
        R"({"cmd":"controller","name":"smc","via":"web 127.0.0.1:51234"})",
        R"({"cmd":"gains_set","values":{"lambda":"12"},"via":"web 127.0.0.1:51234"})",
        R"({"via":"web 127.0.0.1:51234","cmd":"gains_load","file":"/g.yaml"})",
        R"({"cmd":"record_start","file":"a.rec","via":"web 127.0.0.1:51234"})",
        R"({"cmd":"record_stop","via":"web 127.0.0.1:51234"})",
        R"({"cmd":"experiment_start","file":"paper-exp-bump","via":"web 127.0.0.1:51234"})",
        R"({"cmd":"experiment_stop","via":"web 127.0.0.1:51234"})",
    };
    for (const std::string& line : lines) {
        INFO(line);
        FakeLoop loop;
        const Reply r = dispatch(loop, line, peer);
        CHECK(r.ok);
        REQUIRE(loop.calls().size() == 1);
        CHECK(loop.last_origin() == "uid 998 pid 4242 via web 127.0.0.1:51234");
    }
    SECTION("without it the origin is the peer's") {
        FakeLoop loop;
        CHECK(dispatch(loop, R"({"cmd":"arm"})", peer).ok);
        CHECK(loop.last_origin() == "uid 998 pid 4242");
    }
    SECTION("200 bytes and UTF-8 pass") {
        FakeLoop loop;
        CHECK(dispatch(loop, json{{"cmd", "arm"}, {"via", std::string(200, 'v')}}.dump(), peer).ok);
        CHECK(dispatch(loop, R"({"cmd":"arm","via":"web Prüfstand"})", peer).ok);
        CHECK(loop.last_origin() == "uid 998 pid 4242 via web Prüfstand");
    }
}

TEST_CASE("a bad \"via\" is refused naming the field, and status and subscribe take none", "[socket][protocol]") {
    CHECK(refusal(R"({"cmd":"arm","via":""})") == "field \"via\" of cmd \"arm\" must be 1 to 200 bytes long, got 0");
    CHECK(refusal(json{{"cmd", "disarm"}, {"via", std::string(201, 'v')}}.dump()) ==
          "field \"via\" of cmd \"disarm\" must be 1 to 200 bytes long, got 201");
    CHECK(refusal(R"({"cmd":"reset","via":5})") == "field \"via\" of cmd \"reset\" must be a string, got number");
    CHECK(refusal(R"({"cmd":"arm","via":null})") == "field \"via\" of cmd \"arm\" must be a string, got null");
    const std::string control = "field \"via\" of cmd \"gains_set\" must not contain control characters";
    CHECK(refusal(R"({"cmd":"gains_set","values":{"eta":1},"via":"web\nFAKE"})") == control);
    CHECK(refusal(R"({"cmd":"gains_set","values":{"eta":1},"via":"a\u0000b"})") == control);
    CHECK(refusal(R"({"cmd":"gains_set","values":{"eta":1},"via":"a\u007f"})") == control);
    CHECK(refusal(R"({"cmd":"status","via":"web"})") == "unexpected field \"via\" for cmd \"status\"");
    CHECK(refusal(R"({"cmd":"subscribe","via":"web"})") == "unexpected field \"via\" for cmd \"subscribe\"");
}

TEST_CASE("subscribe: its own lane; dispatch alone has no stream to give", "[socket][protocol]") {
    CHECK(request_lane(R"({"cmd":"subscribe"})") == RequestLane::Subscribe);
    CHECK(request_lane(R"({"cmd":"subscribe","x":1})") == RequestLane::Subscribe);  // refused there
    CHECK(refusal(R"({"cmd":"subscribe"})") == "telemetry is not available here");
    CHECK(refusal(R"({"cmd":"subscribe","rate":5})") == "unexpected field \"rate\" for cmd \"subscribe\"");
    CHECK(suspd::daemon::check_subscribe(R"({"cmd":"subscribe"})").ok);
    CHECK(suspd::daemon::check_subscribe("{\"cmd\":\"subscribe\"}\r").ok);
    CHECK(suspd::daemon::check_subscribe(R"({"cmd":"subscribe","rate":5})").error ==
          "unexpected field \"rate\" for cmd \"subscribe\"");
    CHECK_FALSE(suspd::daemon::check_subscribe(R"({"cmd":"status"})").ok);
    CHECK_FALSE(suspd::daemon::check_subscribe("nope").ok);
}

TEST_CASE("suspctl watch subscribes", "[socket][protocol]") {
    CHECK(build_request({"watch"}) == json{{"cmd", "subscribe"}});
    CHECK(usage_error({"watch", "now"}) == "\"watch\" takes no arguments");
}

TEST_CASE("suspctl never sends a via", "[socket][protocol]") {
    for (const auto& words : std::vector<std::vector<std::string>>{
             {"arm"}, {"disarm"}, {"controller", "smc"}, {"gains", "set", "eta=1"}, {"record", "stop"}})
        CHECK_FALSE(build_request(words).contains("via"));
}

TEST_CASE("replies are one line of JSON", "[socket][protocol]") {
    // nlohmann keeps object keys sorted: "data" < "ok", "error" < "ok".
    CHECK(encode_reply(Reply{true, "", json{{"tick", 5}}}) == "{\"data\":{\"tick\":5},\"ok\":true}\n");
    CHECK(encode_reply(Reply{}) == "{\"data\":null,\"ok\":true}\n");
    CHECK(encode_reply(Reply{false, "not IDLE", nullptr}) == "{\"error\":\"not IDLE\",\"ok\":false}\n");
    // A newline inside a message is escaped, so the reply stays one line.
    CHECK(encode_reply(Reply{false, "a\nb", nullptr}) == "{\"error\":\"a\\nb\",\"ok\":false}\n");
    // Invalid UTF-8 (0xFF) is replaced by U+FFFD (EF BF BD) instead of throwing.
    CHECK(encode_reply(Reply{false, "bad \xff byte", nullptr}) == "{\"error\":\"bad \xEF\xBF\xBD byte\",\"ok\":false}\n");
}

TEST_CASE("the client parses the server's replies", "[socket][protocol]") {
    const Reply ok = parse_reply("{\"data\":{\"tick\":5},\"ok\":true}");
    CHECK(ok.ok);
    CHECK(ok.data == json{{"tick", 5}});
    CHECK(parse_reply("{\"ok\":true}").data.is_null());
    const Reply no = parse_reply("{\"error\":\"not IDLE\",\"ok\":false}");
    CHECK_FALSE(no.ok);
    CHECK(no.error == "not IDLE");
    CHECK_THROWS_WITH(parse_reply("garbage"), "the server's reply is not a JSON object");
    CHECK_THROWS_WITH(parse_reply("{\"ok\":1}"), "the server's reply has no boolean \"ok\"");
    CHECK_THROWS_WITH(parse_reply("{\"ok\":false}"), "the server's refusal has no string \"error\"");
}

TEST_CASE("suspctl's words become requests", "[socket][protocol]") {
    CHECK(build_request({"status"}) == json{{"cmd", "status"}});
    CHECK(build_request({"arm"}) == json{{"cmd", "arm"}});
    CHECK(build_request({"disarm"}) == json{{"cmd", "disarm"}});
    CHECK(build_request({"reset"}) == json{{"cmd", "reset"}});
    CHECK(build_request({"controller", "smc-ndob"}) == json{{"cmd", "controller"}, {"name", "smc-ndob"}});
    // Only the first '=' splits: a value may itself contain '='.
    CHECK(build_request({"gains", "set", "lambda=12", "eta=15", "switching=sat=x"}) ==
          json{{"cmd", "gains_set"}, {"values", {{"lambda", "12"}, {"eta", "15"}, {"switching", "sat=x"}}}});
    CHECK(build_request({"gains", "load", "g.yaml"}) == json{{"cmd", "gains_load"}, {"file", "g.yaml"}});
    CHECK(build_request({"record", "start", "/tmp/r.rec"}) == json{{"cmd", "record_start"}, {"file", "/tmp/r.rec"}});
    CHECK(build_request({"record", "stop"}) == json{{"cmd", "record_stop"}});
    CHECK(build_request({"experiment", "start", "paper-exp-bump"}) ==
          json{{"cmd", "experiment_start"}, {"file", "paper-exp-bump"}});
    CHECK(build_request({"experiment", "start", "/srv/e.yaml"}) == json{{"cmd", "experiment_start"}, {"file", "/srv/e.yaml"}});
    CHECK(build_request({"experiment", "stop"}) == json{{"cmd", "experiment_stop"}});
    CHECK(encode_request(build_request({"arm"})) == "{\"cmd\":\"arm\"}\n");
}

TEST_CASE("suspctl's bad words are usage errors", "[socket][protocol]") {
    const std::string list =
        "status, arm, disarm, reset, controller NAME, gains set KEY=VALUE..., gains load FILE, record start FILE, "
        "record stop, experiment start FILE, experiment stop, watch";
    CHECK(usage_error({}) == "no command given (expected " + list + ")");
    CHECK(usage_error({"fly"}) == "unknown command \"fly\" (expected " + list + ")");
    CHECK(usage_error({"arm", "now"}) == "\"arm\" takes no arguments");
    CHECK(usage_error({"controller"}) == "\"controller\" needs exactly one NAME (passive, smc, smc-ndob)");
    CHECK(usage_error({"controller", "smc", "passive"}) == "\"controller\" needs exactly one NAME (passive, smc, smc-ndob)");
    CHECK(usage_error({"gains"}) == "\"gains\" needs \"set KEY=VALUE...\" or \"load FILE\"");
    CHECK(usage_error({"gains", "set"}) == "\"gains set\" needs at least one KEY=VALUE");
    CHECK(usage_error({"gains", "set", "lambda"}) == "\"gains set\": \"lambda\" is not KEY=VALUE");
    CHECK(usage_error({"gains", "set", "=12"}) == "\"gains set\": \"=12\" is not KEY=VALUE");
    CHECK(usage_error({"gains", "set", "lambda="}) == "\"gains set\": \"lambda=\" has no value");
    CHECK(usage_error({"gains", "set", "eta=1", "eta=2"}) == "\"gains set\": key \"eta\" given twice");
    CHECK(usage_error({"gains", "load"}) == "\"gains load\" needs exactly one FILE");
    CHECK(usage_error({"gains", "load", "a", "b"}) == "\"gains load\" needs exactly one FILE");
    CHECK(usage_error({"record"}) == "\"record\" needs \"start FILE\" or \"stop\"");
    CHECK(usage_error({"record", "start"}) == "\"record start\" needs exactly one FILE");
    CHECK(usage_error({"record", "stop", "now"}) == "\"record stop\" takes no arguments");
    CHECK(usage_error({"experiment"}) == "\"experiment\" needs \"start FILE\" or \"stop\"");
    CHECK(usage_error({"experiment", "run", "x"}) == "\"experiment\" needs \"start FILE\" or \"stop\"");
    CHECK(usage_error({"experiment", "start"}) == "\"experiment start\" needs exactly one FILE");
    CHECK(usage_error({"experiment", "start", ""}) == "\"experiment start\" needs exactly one FILE");
    CHECK(usage_error({"experiment", "start", "a", "b"}) == "\"experiment start\" needs exactly one FILE");
    CHECK(usage_error({"experiment", "stop", "now"}) == "\"experiment stop\" takes no arguments");
}

TEST_CASE("every request suspctl builds is one the server accepts", "[socket][protocol]") {
    FakeLoop loop;
    const std::vector<std::vector<std::string>> all = {
        {"status"}, {"arm"}, {"disarm"}, {"reset"}, {"controller", "passive"}, {"gains", "set", "lambda=12", "eta=15"},
        {"gains", "load", "/g.yaml"}, {"record", "start", "/r.rec"}, {"record", "stop"},
        {"experiment", "start", "paper-exp-sin"}, {"experiment", "stop"}};
    for (const auto& words : all) {
        std::string line = encode_request(build_request(words));
        REQUIRE(line.back() == '\n');
        line.pop_back();
        CHECK(dispatch(loop, line).ok);
    }
    CHECK(loop.calls() == Calls{"status", "arm", "disarm", "reset", "controller passive", "gains_set eta=15 lambda=12",
                                "gains_load /g.yaml", "record_start /r.rec", "record_stop",
                                "experiment_start paper-exp-sin", "experiment_stop"});
}
