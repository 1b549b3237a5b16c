// A recording as a MAT v5 file through libmatio: the ticks gathered column by column, then
// one struct `rec` written with one Mat_VarWrite (MAT v5 cannot be appended to).
#include "suspd/recording/mat_export.hpp"

#include <matio.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>

#include "export_fields.hpp"

namespace suspd::daemon {

namespace {

using detail::FieldType;

// What a field is in MAT: its native integer class where that is exact and what MATLAB
// offers (uint64 tick, int64 t_ns, uint32 counts and codes, uint8 enums and flags),
// double for the floats (float32 widened: exact, and MATLAB arithmetic mixing single and
// double would quietly drop to single).
struct MatType {
    matio_classes cls;
    matio_types type;
    std::size_t size;
};
MatType mat_type(FieldType t) noexcept {
    switch (t) {
        case FieldType::U8: return {MAT_C_UINT8, MAT_T_UINT8, 1};
        case FieldType::U32: return {MAT_C_UINT32, MAT_T_UINT32, 4};
        case FieldType::U64: return {MAT_C_UINT64, MAT_T_UINT64, 8};
        case FieldType::I64: return {MAT_C_INT64, MAT_T_INT64, 8};
        case FieldType::F32:
        case FieldType::F64: break;
    }
    return {MAT_C_DOUBLE, MAT_T_DOUBLE, 8};
}

// One tick column in its MAT type.
struct Column {
    const detail::ExportField* field = nullptr;  // null: `t`, seconds from the first tick
    MatType mt{MAT_C_DOUBLE, MAT_T_DOUBLE, 8};
    std::vector<double> f64;
    std::vector<std::uint64_t> u64;
    std::vector<std::int64_t> i64;
    std::vector<std::uint32_t> u32;
    std::vector<std::uint8_t> u8;

    void reserve(std::size_t n) {
        switch (mt.cls) {
            case MAT_C_UINT8: u8.reserve(n); break;
            case MAT_C_UINT32: u32.reserve(n); break;
            case MAT_C_UINT64: u64.reserve(n); break;
            case MAT_C_INT64: i64.reserve(n); break;
            default: f64.reserve(n); break;
        }
    }
    void* data() noexcept {
        switch (mt.cls) {
            case MAT_C_UINT8: return u8.data();
            case MAT_C_UINT32: return u32.data();
            case MAT_C_UINT64: return u64.data();
            case MAT_C_INT64: return i64.data();
            default: return f64.data();
        }
    }
    // Appends this column's value of every tick of a block (grown once, then filled).
    void append(const std::vector<TickRecord>& ticks, std::int64_t t0) {
        if (!field) {
            double* out = grow(f64, ticks.size());
            for (const TickRecord& r : ticks) *out++ = seconds_since(r.t_ns, t0);
            return;
        }
        switch (field->type) {
            case FieldType::U8: fill<std::uint8_t>(u8, ticks); break;
            case FieldType::U32: fill<std::uint32_t>(u32, ticks); break;
            case FieldType::U64: fill<std::uint64_t>(u64, ticks); break;
            case FieldType::I64: fill<std::int64_t>(i64, ticks); break;
            case FieldType::F32: fill<float>(f64, ticks); break;
            case FieldType::F64: fill<double>(f64, ticks); break;
        }
    }

private:
    template <class T>
    static T* grow(std::vector<T>& v, std::size_t k) {
        const std::size_t at = v.size();
        v.resize(at + k);
        return v.data() + at;
    }
    // The field, read as its record type S, into a column of type T.
    template <class S, class T>
    void fill(std::vector<T>& v, const std::vector<TickRecord>& ticks) {
        T* out = grow(v, ticks.size());
        const std::size_t off = field->offset;
        for (const TickRecord& r : ticks) *out++ = static_cast<T>(detail::field_value<S>(r, off));
    }
};

// A matvar owned until handed to a struct or cell (release()).
struct Var {
    matvar_t* v = nullptr;
    explicit Var(matvar_t* p = nullptr) noexcept : v(p) {}
    ~Var() {
        if (v) Mat_VarFree(v);
    }
    Var(const Var&) = delete;
    Var& operator=(const Var&) = delete;
    Var(Var&& o) noexcept : v(o.v) { o.v = nullptr; }
    matvar_t* release() noexcept {
        matvar_t* p = v;
        v = nullptr;
        return p;
    }
};

// matio reports through its log; the last critical message is kept for the error text.
std::string& matio_message() {
    static std::string m;
    return m;
}
void matio_log(int level, char* message) {
    if ((level & (MATIO_LOG_LEVEL_CRITICAL | MATIO_LOG_LEVEL_ERROR)) && message) matio_message() = message;
}

// An n x 1 numeric array over data the caller keeps alive until the write is done.
matvar_t* numeric(const MatType& mt, std::size_t n, void* data) {
    size_t dims[2] = {n, 1};
    return Mat_VarCreate(nullptr, mt.cls, mt.type, 2, dims, n ? data : nullptr, MAT_F_DONT_COPY_DATA);
}

// A 1 x N char array (copied), made safe for matio and MATLAB first.
matvar_t* string_var(std::string_view s) {
    std::size_t chars = 0;
    const std::string safe = mat_safe_utf8(s, chars);
    size_t dims[2] = {chars ? std::size_t{1} : std::size_t{0}, chars};
    return Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UTF8, 2, dims, const_cast<char*>(safe.c_str()), 0);
}

// An m x 1 cell array of strings (a cellstr).
template <class F>
matvar_t* cellstr(std::size_t m, F&& text_of) {
    std::vector<matvar_t*> cells;
    cells.reserve(m);
    for (std::size_t i = 0; i < m; ++i) {
        matvar_t* c = string_var(text_of(i));
        if (!c) {
            for (matvar_t* p : cells) Mat_VarFree(p);
            return nullptr;
        }
        cells.push_back(c);
    }
    size_t dims[2] = {m, 1};
    matvar_t* v = Mat_VarCreate(nullptr, MAT_C_CELL, MAT_T_CELL, 2, dims, m ? cells.data() : nullptr, 0);
    if (!v)
        for (matvar_t* p : cells) Mat_VarFree(p);
    return v;  // owns the cells (it copied the pointer array)
}

// A 1 x 1 struct with the given fields, each filled from `vars` (taken over).
matvar_t* make_struct(const char* name, const std::vector<std::string>& names, std::vector<Var>& vars) {
    std::vector<const char*> cnames;
    for (const std::string& n : names) cnames.push_back(n.c_str());
    size_t dims[2] = {1, 1};
    Var s(Mat_VarCreateStruct(name, 2, dims, cnames.data(), static_cast<unsigned>(cnames.size())));
    if (!s.v) return nullptr;
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (!vars[i].v) return nullptr;
        Mat_VarSetStructFieldByIndex(s.v, i, 0, vars[i].release());
    }
    return s.release();
}

constexpr std::uint64_t kMatVariableLimit = (std::uint64_t{1} << 31) - 1;  // MATLAB's 2 GiB
// A matrix element's framing in a struct: tag, flags, dims, empty name, data tag.
constexpr std::uint64_t kElementOverhead = 8 + 16 + 16 + 8 + 8;
constexpr std::uint64_t pad8(std::uint64_t n) noexcept { return (n + 7) / 8 * 8; }

// The `rec` variable's size in the file, uncompressed (within a few bytes a field).
std::uint64_t estimated_bytes(const std::vector<Column>& cols, std::size_t n, std::size_t header_bytes,
                              const std::vector<ExportedEvent>& events) {
    std::uint64_t b = 1024 + 2 * 64 * (cols.size() + 8);  // struct framing, field names, units
    for (const Column& c : cols) b += kElementOverhead + pad8(std::uint64_t{n} * c.mt.size) + 32;
    b += kElementOverhead + pad8(header_bytes * 3);  // worst case: every byte an U+FFFD
    b += 2 * (kElementOverhead + pad8(8 * events.size()));
    for (const ExportedEvent& e : events) b += 2 * kElementOverhead + 24 + pad8(3 * e.text.size());
    return b;
}

std::string errno_text(int err) { return err ? std::strerror(err) : "write failed"; }

}  // namespace

std::size_t mat_bytes_per_tick() noexcept {
    std::size_t b = 8;  // t
    for (const detail::ExportField& f : detail::export_fields()) b += mat_type(f.type).size;
    return b;
}

std::uint64_t mat_max_ticks() noexcept { return (kMatVariableLimit - (64u << 20)) / mat_bytes_per_tick(); }

std::string mat_safe_utf8(std::string_view s, std::size_t& chars) {
    std::string out;
    out.reserve(s.size());
    chars = 0;
    const auto* p = reinterpret_cast<const unsigned char*>(s.data());
    const std::size_t n = s.size();
    std::size_t i = 0;
    while (i < n) {
        const unsigned c = p[i];
        ++chars;
        if (c < 0x80) {
            out.push_back(static_cast<char>(c));
            ++i;
            continue;
        }
        // The sequence's length and the smallest code point it may encode (no overlong forms).
        std::size_t len = 0;
        std::uint32_t cp = 0, min = 0;
        if ((c & 0xE0) == 0xC0) len = 2, cp = c & 0x1F, min = 0x80;
        else if ((c & 0xF0) == 0xE0) len = 3, cp = c & 0x0F, min = 0x800;
        else if ((c & 0xF8) == 0xF0) len = 4, cp = c & 0x07, min = 0x10000;
        bool ok = len > 0 && i + len <= n;
        for (std::size_t k = 1; ok && k < len; ++k) {
            if ((p[i + k] & 0xC0) != 0x80) ok = false;
            else cp = (cp << 6) | (p[i + k] & 0x3F);
        }
        ok = ok && cp >= min && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF);
        if (ok && cp <= 0xFFFF) {
            out.append(s.substr(i, len));
            i += len;
        } else {
            out.append("\xEF\xBF\xBD");  // U+FFFD: an invalid byte, or a character MATLAB's char cannot hold as one
            i += ok ? len : 1;
        }
    }
    return out;
}

bool export_mat(RecordingReader& reader, const std::string& path, MatExportResult& result,
                const MatExportOptions& options) {
    result = MatExportResult{};
    try {
        // Gather: `t`, then the field table's columns.
        std::vector<Column> cols(1);
        for (const detail::ExportField& f : detail::export_fields()) {
            Column c;
            c.field = &f;
            c.mt = mat_type(f.type);
            cols.push_back(std::move(c));
        }
        const std::uint64_t limit = mat_max_ticks();
        if (options.reserve_ticks > 0) {
            try {
                for (Column& c : cols) c.reserve(static_cast<std::size_t>(std::min(options.reserve_ticks, limit)));
            } catch (const std::bad_alloc&) {
                // Only a guess: the columns grow as they need to.
            }
        }
        std::vector<EventRecord> events;
        std::int64_t t0 = 0;
        std::size_t n = 0;
        RecordingBlock b;
        while (reader.next_block(b)) {
            if (!b.ticks.empty()) {
                if (n == 0) t0 = b.ticks.front().t_ns;
                if (n + b.ticks.size() > limit) {
                    // Keep counting, so the error says how many there are.
                    n += b.ticks.size();
                    continue;
                }
                for (Column& c : cols) c.append(b.ticks, t0);
                n += b.ticks.size();
            }
            events.insert(events.end(), b.events.begin(), b.events.end());
        }
        result.ticks = n;
        if (n > limit) {
            result.error = std::to_string(n) + " ticks are more than a MAT v5 variable holds (" + std::to_string(limit) +
                           ", under 2 GiB); export --csv instead";
            return false;
        }
        // The events' times come from the tick and t_ns columns.
        const Column* tick_col = nullptr;
        const Column* tns_col = nullptr;
        for (const Column& c : cols) {
            if (c.field && c.field->name == "tick" && c.mt.cls == MAT_C_UINT64) tick_col = &c;
            if (c.field && c.field->name == "t_ns" && c.mt.cls == MAT_C_INT64) tns_col = &c;
        }
        result.events = tick_col && tns_col
                            ? timed_events(events, tick_col->u64.data(), tns_col->i64.data(), n,
                                           header_rate_hz(reader.header_json()))
                            : timed_events(events, nullptr, nullptr, 0, 0.0);
        if (estimated_bytes(cols, n, reader.header_json().size(), result.events) > kMatVariableLimit) {
            result.error = "the recording's ticks, header and events together are more than a MAT v5 variable holds "
                           "(2 GiB); export --csv instead";
            return false;
        }

        // Build `rec`: t, the tick fields, units, events, header, tail.
        std::vector<std::string> names{"t"};
        for (const Column& c : cols)
            if (c.field) names.emplace_back(c.field->name);
        std::vector<Var> vars;
        for (Column& c : cols) vars.emplace_back(numeric(c.mt, n, c.data()));
        std::vector<Var> uvars;  // units: a field per column, its unit as the field table writes it
        uvars.emplace_back(string_var("s"));
        for (const Column& c : cols)
            if (c.field) uvars.emplace_back(string_var(c.field->unit));
        Var units(make_struct(nullptr, names, uvars));
        const std::size_t m = result.events.size();  // events: tick, t, kind, text; a row each
        std::vector<std::uint64_t> etick(m);
        std::vector<double> et(m);
        for (std::size_t i = 0; i < m; ++i) etick[i] = result.events[i].tick, et[i] = result.events[i].t;
        std::vector<Var> evars;
        evars.emplace_back(numeric({MAT_C_UINT64, MAT_T_UINT64, 8}, m, etick.data()));
        evars.emplace_back(numeric({MAT_C_DOUBLE, MAT_T_DOUBLE, 8}, m, et.data()));
        evars.emplace_back(cellstr(m, [&](std::size_t i) { return event_kind_name(result.events[i].kind); }));
        evars.emplace_back(cellstr(m, [&](std::size_t i) { return result.events[i].text; }));
        names.emplace_back("units");
        vars.push_back(std::move(units));
        names.emplace_back("events");
        vars.emplace_back(make_struct(nullptr, {"tick", "t", "kind", "text"}, evars));
        names.emplace_back("header");
        vars.emplace_back(string_var(reader.header_json()));
        names.emplace_back("tail");
        vars.emplace_back(string_var(to_string(reader.status().tail)));
        Var rec(make_struct("rec", names, vars));
        if (!rec.v) {
            result.error = "out of memory building the MAT variable";
            return false;
        }

        // Write.
        Mat_LogInitFunc("suspd", &matio_log);
        matio_message().clear();
        errno = 0;
        mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
        if (!mat) {
            result.error = errno_text(errno);
            return false;
        }
        errno = 0;
        const int werr = Mat_VarWrite(mat, rec.v, options.compress ? MAT_COMPRESSION_ZLIB : MAT_COMPRESSION_NONE);
        const int write_errno = errno;
        errno = 0;
        const int cerr = Mat_Close(mat);
        const int close_errno = errno;
        if (werr != MATIO_E_NO_ERROR || cerr != MATIO_E_NO_ERROR) {
            const int e = werr != MATIO_E_NO_ERROR ? write_errno : close_errno;
            result.error = e ? std::strerror(e)
                             : (matio_message().empty() ? "matio error " + std::to_string(werr ? werr : cerr)
                                                        : matio_message());
            return false;
        }
        // matio does not check its fwrite calls: a short file (a full disk) shows only in
        // the size. The variable's tag (after the 128-byte file header) states its length.
        FILE* f = std::fopen(path.c_str(), "rb");
        std::uint32_t tag[2] = {0, 0};
        struct stat st {};
        const bool tag_ok = f && std::fseek(f, 128, SEEK_SET) == 0 && std::fread(tag, 4, 2, f) == 2;
        if (f) std::fclose(f);
        if (!tag_ok || ::stat(path.c_str(), &st) != 0 ||
            static_cast<std::uint64_t>(st.st_size) != 136 + std::uint64_t{tag[1]}) {
            result.error = "the file came out short: " + errno_text(write_errno ? write_errno : close_errno);
            return false;
        }
        return true;
    } catch (const std::bad_alloc&) {
        result.error = "out of memory (a MAT export holds every tick in memory: " +
                       std::to_string(mat_bytes_per_tick()) + " bytes a tick)";
        return false;
    }
}

}  // namespace suspd::daemon
