// A recording as CSV: one row per tick (and optionally one per event), no loss of precision;
// and what the CSV and MAT exports share (column names, event times).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numeric>
#include <ostream>

#include <nlohmann/json.hpp>

#include "export_fields.hpp"
#include "suspd/recording/record_fields.hpp"
#include "suspd/recording/recording.hpp"

namespace suspd::daemon {

std::string csv_column_name(std::string_view name, std::string_view unit) {
    std::string s(name);
    if (unit != "-" && !unit.empty()) {
        s.push_back('[');
        s.append(unit);
        s.push_back(']');
    }
    return s;
}

// The field table names the columns, so the CSV and the header always agree.
const std::vector<std::string_view>& csv_columns() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> c{"t[s]"};
        for (const RecordField& f : tick_fields()) c.push_back(csv_column_name(f.name, f.unit));
        return c;
    }();
    static const std::vector<std::string_view> cols(names.begin(), names.end());
    return cols;
}

double seconds_since(std::int64_t t_ns, std::int64_t t0_ns) noexcept {
    std::int64_t d = 0;
    if (!__builtin_sub_overflow(t_ns, t0_ns, &d)) return static_cast<double>(d) / 1e9;
    return (static_cast<double>(t_ns) - static_cast<double>(t0_ns)) / 1e9;
}

double header_rate_hz(std::string_view header_json) noexcept {
    try {
        const nlohmann::json j = nlohmann::json::parse(header_json, nullptr, false);
        if (!j.is_object()) return 0.0;
        const auto it = j.find("rate_hz");
        if (it == j.end() || !it->is_number()) return 0.0;
        const double r = it->get<double>();
        return std::isfinite(r) && r > 0.0 ? r : 0.0;
    } catch (...) {
        return 0.0;
    }
}

std::vector<ExportedEvent> timed_events(const std::vector<EventRecord>& events, const std::uint64_t* ticks,
                                        const std::int64_t* t_ns, std::size_t n, double rate_hz) {
    std::vector<ExportedEvent> out;
    out.reserve(events.size());
    if (events.empty()) return out;
    // Tick numbers are normally increasing; a file that is not gets an index sorted by them.
    std::vector<std::size_t> order;
    if (!std::is_sorted(ticks, ticks + n)) {
        order.resize(n);
        std::iota(order.begin(), order.end(), std::size_t{0});
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ticks[a] < ticks[b]; });
    }
    auto at = [&](std::size_t k) { return order.empty() ? k : order[k]; };
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const EventRecord& e : events) {
        double t = nan;
        if (n > 0) {
            // First position whose tick is not below the event's.
            std::size_t lo = 0, hi = n;
            while (lo < hi) {
                const std::size_t mid = lo + (hi - lo) / 2;
                if (ticks[at(mid)] < e.tick) lo = mid + 1;
                else hi = mid;
            }
            if (lo < n && ticks[at(lo)] == e.tick) {
                t = seconds_since(t_ns[at(lo)], t_ns[0]);
            } else if (rate_hz > 0.0) {
                // The nearest recorded tick (the earlier one on a tie), then the nominal period.
                std::size_t k = lo;
                if (lo == n || (lo > 0 && e.tick - ticks[at(lo - 1)] <= ticks[at(lo)] - e.tick)) k = lo - 1;
                const std::uint64_t near = ticks[at(k)];
                const double dticks = near <= e.tick ? static_cast<double>(e.tick - near)
                                                     : -static_cast<double>(near - e.tick);
                // In nanoseconds first, so whole periods stay exact (0.299 s + 1 ms is 0.3 s).
                std::int64_t d = 0;
                const double base = __builtin_sub_overflow(t_ns[at(k)], t_ns[0], &d)
                                        ? static_cast<double>(t_ns[at(k)]) - static_cast<double>(t_ns[0])
                                        : static_cast<double>(d);
                t = (base + dticks * (1e9 / rate_hz)) / 1e9;
            }
        }
        out.push_back({e.tick, t, e.kind, std::string(event_text(e))});
    }
    return out;
}

std::string event_kind_name(EventKind k) {
    const std::string_view n = to_string(k);
    if (n != "unknown") return std::string(n);
    return std::to_string(static_cast<unsigned>(k));
}

namespace {

// Appends a number in shortest round-trip form (to_chars), so the CSV loses nothing.
template <class T>
void put_num(std::string& line, T v) {
    char tmp[40];
    const auto res = std::to_chars(tmp, tmp + sizeof tmp, v);
    line.append(tmp, res.ptr);
}

// Writes a number at p in shortest round-trip form; returns the end. p has room for 40.
template <class T>
char* put(char* p, T v) {
    return std::to_chars(p, p + 40, v).ptr;
}

// The longest row: 31 numbers of at most 40 characters and their separators.
constexpr std::size_t kMaxRow = 41 * (1 + kTickFieldCount);

// Writes one tick's row at p (kMaxRow bytes of room); returns the end.
char* put_row(char* p, const TickRecord& r, std::int64_t t0) {
    using detail::FieldType;
    using detail::field_value;
    p = put(p, seconds_since(r.t_ns, t0));
    for (const detail::ExportField& f : detail::export_fields()) {
        *p++ = ',';
        switch (f.type) {
            case FieldType::U8: p = put(p, unsigned{field_value<std::uint8_t>(r, f.offset)}); break;
            case FieldType::U32: p = put(p, field_value<std::uint32_t>(r, f.offset)); break;
            case FieldType::U64: p = put(p, field_value<std::uint64_t>(r, f.offset)); break;
            case FieldType::I64: p = put(p, field_value<std::int64_t>(r, f.offset)); break;
            case FieldType::F32: p = put(p, field_value<float>(r, f.offset)); break;
            case FieldType::F64: p = put(p, field_value<double>(r, f.offset)); break;
        }
    }
    *p++ = '\n';
    return p;
}

}  // namespace

void write_events_csv(std::ostream& out, const std::vector<ExportedEvent>& events) {
    std::string line = "tick,t[s],kind,text\n";
    for (const ExportedEvent& e : events) {
        put_num(line, e.tick);
        line.push_back(',');
        if (!std::isnan(e.t)) put_num(line, e.t);
        line.push_back(',');
        line.append(event_kind_name(e.kind));
        line.append(",\"");
        for (char c : e.text) {
            if (c == '"') line.push_back('"');  // RFC 4180: a quote inside quotes is doubled
            line.push_back(c);
        }
        line.append("\"\n");
        if (line.size() > (1u << 16)) {
            out.write(line.data(), static_cast<std::streamsize>(line.size()));
            line.clear();
        }
    }
    out.write(line.data(), static_cast<std::streamsize>(line.size()));
}

std::uint64_t export_csv(RecordingReader& reader, std::ostream& out, std::ostream* events_out) {
    const auto& cols = csv_columns();
    std::string head;
    for (std::size_t i = 0; i < cols.size(); ++i) {
        if (i) head.push_back(',');
        head.append(cols[i]);
    }
    head.push_back('\n');
    out.write(head.data(), static_cast<std::streamsize>(head.size()));
    // Rows are formatted straight into one buffer, written out whenever it is nearly full.
    std::vector<char> buf(1u << 18);
    char* const end = buf.data() + buf.size();
    char* p = buf.data();
    // For the events' times: every tick's number and time (16 bytes a tick), only if asked.
    std::vector<std::uint64_t> ticks;
    std::vector<std::int64_t> times;
    std::vector<EventRecord> events;
    std::uint64_t rows = 0;
    std::int64_t t0 = 0;
    RecordingBlock b;
    while (reader.next_block(b)) {
        for (const TickRecord& t : b.ticks) {
            if (rows++ == 0) t0 = t.t_ns;
            if (static_cast<std::size_t>(end - p) < kMaxRow) {
                out.write(buf.data(), p - buf.data());
                p = buf.data();
            }
            p = put_row(p, t, t0);
        }
        if (events_out) {
            for (const TickRecord& t : b.ticks) {
                ticks.push_back(t.tick);
                times.push_back(t.t_ns);
            }
            events.insert(events.end(), b.events.begin(), b.events.end());
        }
    }
    out.write(buf.data(), p - buf.data());
    if (events_out)
        write_events_csv(*events_out,
                         timed_events(events, ticks.data(), times.data(), ticks.size(), header_rate_hz(reader.header_json())));
    return rows;
}

}  // namespace suspd::daemon
