// Fuzz target: a POST /api/command body of any bytes, as `suspd web` receives it. The
// whitelist must answer every body (never throw, never crash): either a refusal with a
// reason, or exactly one request line whose cmd is on the list and whose "via" is the web's
// own (a page's "via" never gets through).
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "suspd/web/command_whitelist.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view body(reinterpret_cast<const char*>(data), size);
    const std::string via = "web 127.0.0.1:51234";
    const suspd::web::WebCommand c = suspd::web::web_command(body, via);
    if (!c.ok) {
        if (c.error.empty() || !c.line.empty()) std::abort();
        return 0;
    }
    if (c.line.empty() || c.line.back() != '\n' || c.line.find('\n') != c.line.size() - 1) std::abort();
    const auto j = nlohmann::json::parse(c.line, nullptr, false);
    if (!j.is_object() || !j.contains("cmd") || !j["cmd"].is_string()) std::abort();
    if (j.value("via", std::string()) != via) std::abort();
    bool listed = false;
    for (const char* cmd : suspd::web::web_commands()) listed = listed || j["cmd"] == cmd;
    if (!listed) std::abort();
    // The body itself had no "via": the only one is ours.
    const auto in = nlohmann::json::parse(body.begin(), body.end(), nullptr, false);
    if (!in.is_object() || in.contains("via")) std::abort();
    return 0;
}
