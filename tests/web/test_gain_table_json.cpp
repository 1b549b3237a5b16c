// GET /api/gain_table is control::gain_fields(), field for field.
#include <catch2/catch.hpp>

#include "suspd/control/gain_table.hpp"
#include "suspd/web/gain_table_json.hpp"

TEST_CASE("web/gain_table: every field of the table, in order, with its bounds") {
    const auto j = suspd::web::gain_table_json();
    const auto fields = suspd::control::gain_fields();
    REQUIRE(j.is_array());
    REQUIRE(j.size() == fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i) {
        const auto& f = fields[i];
        INFO(f.key);
        CHECK(j[i]["key"] == f.key);
        CHECK(j[i]["help"] == f.help);
        CHECK(j[i]["lo_open"] == f.lo_open);
        CHECK(j[i]["hi_open"] == f.hi_open);
        CHECK(j[i].size() == 9);
    }
    // Hand-checked entries: lambda (a number), switching (a choice), adaptive.enabled (a flag).
    const auto& lambda = j[0];
    CHECK(lambda["key"] == "lambda");
    CHECK(lambda["type"] == "number");
    CHECK(lambda["lo"].is_number());
    CHECK(lambda["choices"].empty());
    bool saw_switching = false, saw_flag = false;
    for (const auto& e : j) {
        if (e["key"] == "switching") {
            saw_switching = true;
            CHECK(e["type"] == "choice");
            CHECK(e["choices"] == nlohmann::json{"sat", "sign"});
            CHECK(e["lo"].is_null());
        }
        if (e["key"] == "adaptive.enabled") {
            saw_flag = true;
            CHECK(e["type"] == "flag");
        }
        CHECK((e["lo"].is_number() || e["lo"].is_null()));
        CHECK((e["hi"].is_number() || e["hi"].is_null()));
    }
    CHECK(saw_switching);
    CHECK(saw_flag);
}
