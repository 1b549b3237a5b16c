// The experiment marks' text: format_mark (real-time, snprintf) and parse_mark (tolerant).
#include "suspd/realtime/experiment_marks.hpp"

#include <charconv>
#include <cstdio>
#include <cstring>

namespace suspd::daemon {

namespace {

const char* head(MarkKind k) noexcept {
    switch (k) {
        case MarkKind::ExperimentStart: return "experiment start";
        case MarkKind::SegmentStart: return "segment start";
        case MarkKind::WindowStart: return "window start";
        case MarkKind::WindowEnd: return "window end";
        case MarkKind::SegmentEnd: return "segment end";
        case MarkKind::ExperimentEnd: return "experiment end";
    }
    return "?";
}

// Appends " key=value" with the value made one word (spaces and '=' become '_').
void put(char* buf, std::size_t size, std::size_t& len, const char* key, std::string_view v) noexcept {
    if (v.empty() || len + 1 >= size) return;
    int n = std::snprintf(buf + len, size - len, " %s=", key);
    if (n < 0) return;
    len = len + static_cast<std::size_t>(n) < size ? len + static_cast<std::size_t>(n) : size - 1;
    for (char c : v) {
        if (len + 1 >= size) break;
        buf[len++] = (c == ' ' || c == '=' || c == '\t' || c == '\n' || c == '\0') ? '_' : c;
    }
    buf[len] = '\0';
}

void put(char* buf, std::size_t size, std::size_t& len, const char* key, int v) noexcept {
    if (len + 1 >= size) return;
    const int n = std::snprintf(buf + len, size - len, " %s=%d", key, v);
    if (n < 0) return;
    len = len + static_cast<std::size_t>(n) < size ? len + static_cast<std::size_t>(n) : size - 1;
}

bool to_int(std::string_view s, int& out) noexcept {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

std::size_t format_mark(char* buf, std::size_t size, const MarkView& m) noexcept {
    if (buf == nullptr || size == 0) return 0;
    const int n0 = std::snprintf(buf, size, "%s", head(m.kind));
    if (n0 < 0) {
        buf[0] = '\0';
        return 0;
    }
    std::size_t len = static_cast<std::size_t>(n0) < size ? static_cast<std::size_t>(n0) : size - 1;
    switch (m.kind) {
        case MarkKind::ExperimentStart:
            put(buf, size, len, "name", m.name);
            put(buf, size, len, "segments", m.of);
            put(buf, size, len, "repetitions", m.rep);
            break;
        case MarkKind::SegmentStart:
            put(buf, size, len, "n", m.n);
            put(buf, size, len, "of", m.of);
            put(buf, size, len, "rep", m.rep);
            put(buf, size, len, "controller", m.controller);
            put(buf, size, len, "road", m.road);
            break;
        case MarkKind::WindowStart:
        case MarkKind::WindowEnd:
        case MarkKind::SegmentEnd: put(buf, size, len, "n", m.n); break;
        case MarkKind::ExperimentEnd:
            put(buf, size, len, "reason", m.reason);
            put(buf, size, len, "fault", m.fault);
            if (m.n > 0) put(buf, size, len, "n", m.n);
            break;
    }
    return len;
}

std::optional<Mark> parse_mark(std::string_view text) noexcept {
    try {
        static constexpr MarkKind kinds[] = {MarkKind::ExperimentStart, MarkKind::SegmentStart, MarkKind::WindowStart,
                                             MarkKind::WindowEnd,       MarkKind::SegmentEnd,   MarkKind::ExperimentEnd};
        Mark m;
        std::string_view rest;
        bool found = false;
        for (MarkKind k : kinds) {
            const std::string_view h = head(k);
            if (text.substr(0, h.size()) == h && (text.size() == h.size() || text[h.size()] == ' ')) {
                m.kind = k;
                rest = text.substr(h.size());
                found = true;
                break;
            }
        }
        if (!found) return std::nullopt;
        while (!rest.empty()) {
            while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
            const std::size_t end = rest.find(' ');
            const std::string_view word = rest.substr(0, end);
            rest = end == std::string_view::npos ? std::string_view{} : rest.substr(end);
            if (word.empty()) continue;
            const std::size_t eq = word.find('=');
            if (eq == std::string_view::npos || eq == 0) return std::nullopt;
            const std::string_view key = word.substr(0, eq), val = word.substr(eq + 1);
            int* num = key == "n" ? &m.n
                       : (key == "of" || key == "segments") ? &m.of
                       : (key == "rep" || key == "repetitions") ? &m.rep
                                                                : nullptr;
            if (num != nullptr) {
                if (!to_int(val, *num)) return std::nullopt;
            } else if (key == "name") {
                m.name = val;
            } else if (key == "controller") {
                m.controller = val;
            } else if (key == "road") {
                m.road = val;
            } else if (key == "reason") {
                m.reason = val;
            } else if (key == "fault") {
                m.fault = val;
            }  // an unknown key is kept for later formats: ignored
        }
        return m;
    } catch (...) {  // std::bad_alloc only
        return std::nullopt;
    }
}

}  // namespace suspd::daemon
