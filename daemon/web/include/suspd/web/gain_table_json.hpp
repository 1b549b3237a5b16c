// GET /api/gain_table: control::gain_fields() as JSON, so the page builds its gain panel from
// the same table as the config reader, the overrides and suspctl (no second list to drift).
#pragma once
#include <nlohmann/json.hpp>

namespace suspd::web {

// [{"key","type":"number|flag|choice","unit","lo","hi","lo_open","hi_open","help","choices":[..]}]
// in the table's order. Unbounded ends are null (JSON has no infinity).
nlohmann::json gain_table_json();

}  // namespace suspd::web
