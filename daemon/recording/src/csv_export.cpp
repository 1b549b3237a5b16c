// A recording as CSV: one row per tick (and optionally one per event), no loss of precision.
#include <charconv>
#include <ostream>

#include "suspd/recording/record_fields.hpp"
#include "suspd/recording/recording.hpp"

namespace suspd::daemon {


// The header's field table names the columns, so the CSV and the header always agree.
const std::vector<std::string_view>& csv_columns() {
    static const std::vector<std::string_view> cols = [] {
        std::vector<std::string_view> c;
        for (const RecordField& f : tick_fields()) c.push_back(f.name);
        return c;
    }();
    return cols;
}

namespace {

// Appends a number in shortest round-trip form (to_chars), so the CSV loses nothing.
template <class T>
void put_num(std::string& line, T v) {
    char tmp[32];
    const auto res = std::to_chars(tmp, tmp + sizeof tmp, v);
    line.append(tmp, res.ptr);
    line.push_back(',');
}

void put_row(std::string& line, const TickRecord& r) {
    line.clear();
    put_num(line, r.tick);
    put_num(line, r.t_ns);
    put_num(line, r.counter[0]);
    put_num(line, r.counter[1]);
    for (auto a : r.ai) put_num(line, a);
    for (double v : {r.x_chassis, r.x_wheel, r.x_road, r.acc, r.x1, r.x2, r.x3, r.x4, r.d1hat, r.d2hat,
                     r.S, r.u_cmd, r.u_out})
        put_num(line, v);
    put_num(line, r.latency_us);
    put_num(line, r.compute_us);
    put_num(line, static_cast<unsigned>(r.state));
    put_num(line, static_cast<unsigned>(r.controller));
    put_num(line, static_cast<unsigned>(r.fault));
    put_num(line, static_cast<unsigned>(r.daq_status));
    put_num(line, r.overruns);
    put_num(line, static_cast<unsigned>(r.saturated));
    put_num(line, r.missed);
    line.back() = '\n';  // the last comma ends the row
}

void put_event_row(std::string& line, const EventRecord& e) {
    line.clear();
    put_num(line, e.tick);
    line.append(to_string(e.kind));
    line.append(",\"");
    for (char c : event_text(e)) {
        if (c == '"') line.push_back('"');  // RFC 4180: a quote inside quotes is doubled
        line.push_back(c);
    }
    line.append("\"\n");
}

}  // namespace

std::uint64_t export_csv(RecordingReader& reader, std::ostream& out, std::ostream* events_out) {
    const auto& cols = csv_columns();
    for (std::size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cols[i];
    out << '\n';
    if (events_out) *events_out << "tick,kind,text\n";
    std::uint64_t rows = 0;
    std::string line;
    RecordingBlock b;
    while (reader.next_block(b)) {
        for (const auto& t : b.ticks) {
            put_row(line, t);
            out << line;
            ++rows;
        }
        if (events_out)
            for (const auto& e : b.events) {
                put_event_row(line, e);
                *events_out << line;
            }
    }
    return rows;
}

}  // namespace suspd::daemon
