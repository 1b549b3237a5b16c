// The summary behind `suspd recording info`: header, ticks, events, tail and gaps.
#include "suspd/recording/recording_info.hpp"

#include <algorithm>
#include <cstdio>

#include "suspd/control/types.hpp"

namespace suspd::daemon {

namespace {

// The header is untrusted too: a key of the wrong type reads as absent, never throws.
std::string string_at(const nlohmann::json& j, const char* key) {
    const auto it = j.find(key);
    return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

std::string build_text(const nlohmann::json& j) {
    const auto it = j.find("build");
    if (it == j.end() || !it->is_object()) return {};
    std::string out;
    for (const char* k : {"git", "compiler", "build_type"}) {
        const std::string v = string_at(*it, k);
        if (v.empty()) continue;
        if (!out.empty()) out += ", ";
        out += v;
    }
    return out;
}

void read_header(RecordingInfo& info, const std::string& text) {
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
        info.header_error = j.is_discarded() ? "the header is not JSON" : "the header JSON is not an object";
        return;
    }
    info.header_json_ok = true;
    info.suspd_version = string_at(j, "suspd_version");
    info.build = build_text(j);
    info.backend = string_at(j, "backend");
    info.start_time = string_at(j, "start_time");
    info.controller = string_at(j, "controller");
    const auto rate = j.find("rate_hz");
    if (rate != j.end() && rate->is_number()) info.rate_hz = rate->get<double>();
}

std::string controller_name(std::uint8_t c) {
    return c <= static_cast<std::uint8_t>(control::ControllerKind::SmcNdob)
               ? control::to_string(static_cast<control::ControllerKind>(c))
               : "controller " + std::to_string(c);
}

std::string state_name(LoopState s) {
    const std::string n = to_string(s);
    return n != "?" ? n : "state " + std::to_string(static_cast<unsigned>(s));
}

std::string fault_name(FaultCause c) {
    const std::string n = to_string(c);
    return n != "?" ? n : "cause " + std::to_string(static_cast<unsigned>(c));
}

class Summarizer {
public:
    explicit Summarizer(RecordingInfo& info) : info_(info) {}

    void tick(const TickRecord& t) {
        RecordingInfo& in = info_;
        in.missed_slots += t.missed;
        if (in.ticks == 0) {
            in.first_tick = t.tick;
            in.first_t_ns = t.t_ns;
        } else {
            if (t.tick <= prev_.tick) ++in.out_of_order;
            else if (t.tick - prev_.tick > 1) {
                const std::uint64_t missing = t.tick - prev_.tick - 1;
                in.missing_ticks += missing;
                if (in.tick_gaps.size() < kInfoMaxListed) in.tick_gaps.push_back({prev_.tick, missing});
                else ++in.tick_gaps_not_listed;
            }
            if (t.state != prev_.state) {
                if (t.state == LoopState::Fault) derived(t.tick, "fault", fault_name(t.fault));
                else derived(t.tick, "state", state_name(prev_.state) + " -> " + state_name(t.state));
            }
            if (t.controller != prev_.controller)
                derived(t.tick, "controller", controller_name(prev_.controller) + " -> " + controller_name(t.controller));
        }
        in.last_tick = t.tick;
        in.last_t_ns = t.t_ns;
        ++in.ticks;
        prev_ = t;
    }

    void event(const EventRecord& e) {
        ++info_.event_records;
        add(file_events_, {e.tick, to_string(e.kind), std::string(event_text(e)), "event"});
    }

    // Both lists are in file order; the merge keeps that order within each at equal ticks.
    void finish() {
        info_.events.reserve(file_events_.size() + tick_events_.size());
        std::merge(file_events_.begin(), file_events_.end(), tick_events_.begin(), tick_events_.end(),
                   std::back_inserter(info_.events),
                   [](const InfoEvent& a, const InfoEvent& b) { return a.tick < b.tick; });
        // A hostile file's events need not be in tick order: a stable sort keeps the rest.
        std::stable_sort(info_.events.begin(), info_.events.end(),
                         [](const InfoEvent& a, const InfoEvent& b) { return a.tick < b.tick; });
    }

private:
    void derived(std::uint64_t tick, const char* kind, std::string text) {
        add(tick_events_, {tick, kind, std::move(text), "ticks"});
    }
    void add(std::vector<InfoEvent>& to, InfoEvent e) {
        if (file_events_.size() + tick_events_.size() < kInfoMaxListed) to.push_back(std::move(e));
        else ++info_.events_not_listed;
    }

    RecordingInfo& info_;
    TickRecord prev_{};
    std::vector<InfoEvent> file_events_, tick_events_;
};

// Event texts and header strings come from the file: control bytes are shown escaped.
std::string printable(const std::string& s) {
    std::string out;
    for (const char c : s) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u == 0x7f) {
            char esc[8];
            std::snprintf(esc, sizeof esc, "\\x%02x", u);
            out += esc;
        } else {
            out.push_back(c);
        }
    }
    return out;
}

std::string or_unknown(const std::string& s) { return s.empty() ? "?" : printable(s); }

std::string tail_text(const ReadStatus& s) {
    // The reader's message ends "at offset N"; the line says the offset first, once.
    const std::string at = " at offset " + std::to_string(s.tail_offset);
    std::string why = s.message;
    if (why.size() >= at.size() && why.compare(why.size() - at.size(), at.size(), at) == 0)
        why.resize(why.size() - at.size());
    switch (s.tail) {
        case TailState::Clean: return "clean";
        case TailState::Torn: return "torn" + at + " (" + why + ")";
        case TailState::Corrupt: return "corrupt block" + at + " (" + why + ")";
    }
    return "unknown";
}

}  // namespace

bool RecordingInfo::intact() const noexcept {
    return recording && header_json_ok && status.tail == TailState::Clean && status.gaps.empty() &&
           missing_ticks == 0 && out_of_order == 0;
}

double RecordingInfo::duration_s() const noexcept {
    // In double: a hostile file's t_ns may be anything, and int64 subtraction could overflow.
    return ticks < 2 ? 0.0 : (static_cast<double>(last_t_ns) - static_cast<double>(first_t_ns)) * 1e-9;
}

RecordingInfo summarize_recording(const std::string& path) {
    RecordingInfo info;
    info.path = path;
    RecordingReader reader;
    if (!reader.open(path)) {
        info.error = reader.error();
        return info;
    }
    info.recording = true;
    info.format_version = reader.format_version();
    read_header(info, reader.header_json());
    Summarizer sum(info);
    info.status = reader.for_each([&sum](const TickRecord& t) { sum.tick(t); },
                                  [&sum](const EventRecord& e) { sum.event(e); });
    sum.finish();
    return info;
}

nlohmann::json info_json(const RecordingInfo& in) {
    if (!in.recording) return {{"file", in.path}, {"recording", false}, {"error", in.error}};
    auto opt = [](const std::string& s) { return s.empty() ? nlohmann::json(nullptr) : nlohmann::json(s); };
    nlohmann::json j;
    j["file"] = in.path;
    j["recording"] = true;
    j["intact"] = in.intact();
    j["format_version"] = in.format_version;
    j["header"] = {{"json_ok", in.header_json_ok},
                   {"error", opt(in.header_error)},
                   {"suspd_version", opt(in.suspd_version)},
                   {"build", opt(in.build)},
                   {"backend", opt(in.backend)},
                   {"rate_hz", in.rate_hz > 0 ? nlohmann::json(in.rate_hz) : nlohmann::json(nullptr)},
                   {"start_time", opt(in.start_time)},
                   {"controller", opt(in.controller)}};
    j["ticks"] = in.ticks;
    j["first_tick"] = in.ticks ? nlohmann::json(in.first_tick) : nlohmann::json(nullptr);
    j["last_tick"] = in.ticks ? nlohmann::json(in.last_tick) : nlohmann::json(nullptr);
    j["duration_s"] = in.duration_s();
    j["missed_slots"] = in.missed_slots;
    j["missing_ticks"] = in.missing_ticks;
    j["out_of_order_ticks"] = in.out_of_order;
    nlohmann::json tg = nlohmann::json::array();
    for (const TickGap& g : in.tick_gaps) tg.push_back({{"after_tick", g.after_tick}, {"missing", g.missing}});
    j["tick_gaps"] = std::move(tg);
    j["tick_gaps_not_listed"] = in.tick_gaps_not_listed;
    j["event_records"] = in.event_records;
    nlohmann::json ev = nlohmann::json::array();
    for (const InfoEvent& e : in.events)
        ev.push_back({{"tick", e.tick}, {"kind", e.kind}, {"text", e.text}, {"source", e.source}});
    j["events"] = std::move(ev);
    j["events_not_listed"] = in.events_not_listed;
    j["blocks"] = in.status.blocks;
    j["unknown_blocks"] = in.status.skipped_blocks;
    j["tail"] = {{"state", to_string(in.status.tail)},
                 {"offset", in.status.tail_offset},
                 {"reason", opt(in.status.message)}};
    nlohmann::json gaps = nlohmann::json::array();
    for (const Gap& g : in.status.gaps) gaps.push_back({{"offset", g.offset}, {"bytes", g.bytes}, {"reason", g.reason}});
    j["gaps"] = std::move(gaps);
    j["gap_bytes"] = in.status.gap_bytes;
    return j;
}

std::string info_text(const RecordingInfo& in) {
    if (!in.recording) return printable(in.error) + "\n";
    std::string o;
    auto line = [&o](const char* key, const std::string& value) {
        char k[16];
        std::snprintf(k, sizeof k, "%-11s", key);
        o += k;
        o += value;
        o += '\n';
    };
    line("recording", printable(in.path));
    std::string version = "format " + std::to_string(in.format_version);
    if (in.format_version < kFormatVersion) version += " (older: no road_cmd, read as 0)";
    version += ", suspd " + or_unknown(in.suspd_version);
    if (!in.build.empty()) version += " (" + printable(in.build) + ")";
    line("version", version);
    if (!in.header_json_ok) line("header", in.header_error);
    char rate[32];
    std::snprintf(rate, sizeof rate, "%g Hz", in.rate_hz);
    line("backend", or_unknown(in.backend) + ", " + (in.rate_hz > 0 ? std::string(rate) : std::string("rate ?")) +
                        ", controller " + or_unknown(in.controller));
    line("start", or_unknown(in.start_time));
    char dur[48];
    std::snprintf(dur, sizeof dur, "%.3f s", in.duration_s());
    std::string ticks = std::to_string(in.ticks);
    if (in.ticks != 0)
        ticks += " (" + std::to_string(in.first_tick) + ".." + std::to_string(in.last_tick) + "), " + dur + ", " +
                 std::to_string(in.missed_slots) + " missed slots";
    line("ticks", ticks);
    line("events", std::to_string(in.event_records) + " event records");
    line("blocks", std::to_string(in.status.blocks) + (in.status.skipped_blocks != 0
                                                          ? ", " + std::to_string(in.status.skipped_blocks) +
                                                                " of an unknown kind (a newer writer)"
                                                          : std::string()));
    line("tail", tail_text(in.status));
    if (in.status.gaps.empty()) {
        line("gaps", "none");
    } else {
        line("gaps", std::to_string(in.status.gaps.size()) + ", " + std::to_string(in.status.gap_bytes) +
                         " bytes skipped");
        for (const Gap& g : in.status.gaps)
            o += "           at offset " + std::to_string(g.offset) + ": " + std::to_string(g.bytes) + " bytes (" +
                 g.reason + ")\n";
    }
    std::string missing = std::to_string(in.missing_ticks) + " ticks missing";
    if (in.out_of_order != 0) missing += ", " + std::to_string(in.out_of_order) + " out of order";
    line("tick gaps", missing);
    for (const TickGap& g : in.tick_gaps)
        o += "           after tick " + std::to_string(g.after_tick) + ": " + std::to_string(g.missing) + "\n";
    if (in.tick_gaps_not_listed != 0) o += "           (" + std::to_string(in.tick_gaps_not_listed) + " more)\n";
    o += "\nevents:\n";
    for (const InfoEvent& e : in.events) {
        char head[64];
        std::snprintf(head, sizeof head, "  tick %10llu  %-13s ", static_cast<unsigned long long>(e.tick),
                      e.kind.c_str());
        o += head;
        o += printable(e.text);
        o += '\n';
    }
    if (in.events_not_listed != 0) o += "  (" + std::to_string(in.events_not_listed) + " more not listed)\n";
    o += in.intact() ? "intact\n" : "DAMAGED: read what could be read (see tail and gaps above)\n";
    return o;
}

}  // namespace suspd::daemon
