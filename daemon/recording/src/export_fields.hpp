// The tick field table as the exporters walk it: each field's offset and value type,
// resolved once from record_fields.hpp's type names (internal to the recording room).
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

#include "suspd/realtime/tick_record.hpp"
#include "suspd/recording/record_fields.hpp"

namespace suspd::daemon::detail {

enum class FieldType : std::uint8_t { U8, U32, U64, I64, F32, F64 };

struct ExportField {
    std::string_view name;
    std::string_view unit;
    std::size_t offset = 0;
    FieldType type = FieldType::F64;
};

// One entry per tick_fields() row, in its order. The table's types are pinned to the
// struct by static_asserts, so every name here is one of the six.
inline const std::vector<ExportField>& export_fields() {
    static const std::vector<ExportField> fields = [] {
        std::vector<ExportField> v;
        for (const RecordField& f : tick_fields()) {
            FieldType t = FieldType::F64;
            if (f.type == "uint8") t = FieldType::U8;
            else if (f.type == "uint32") t = FieldType::U32;
            else if (f.type == "uint64") t = FieldType::U64;
            else if (f.type == "int64") t = FieldType::I64;
            else if (f.type == "float32") t = FieldType::F32;
            v.push_back({f.name, f.unit, f.offset, t});
        }
        return v;
    }();
    return fields;
}

// The field's value in the record, as its own type.
template <class T>
inline T field_value(const TickRecord& r, std::size_t offset) noexcept {
    T v;
    std::memcpy(&v, reinterpret_cast<const unsigned char*>(&r) + offset, sizeof v);
    return v;
}

}  // namespace suspd::daemon::detail
