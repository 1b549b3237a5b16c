// The paper's experimental results (Ho, Tran & Ahn 2021, Section 5.2: Table 4, sin road,
// 0.01 m at 0.5 Hz; Table 5, bump road compressed to 0.01 m), for the report of the same
// experiment on this bench to print beside its own.
#pragma once
#include <array>
#include <cstddef>

#include "suspd/offline/report.hpp"

namespace suspd::daemon {

struct PaperTable {
    const char* name;        // "Table 4"
    const char* road;        // what the paper played
    const char* experiment;  // the experiment file that plays it (config/experiments/)
    static constexpr std::size_t kControllers = 3;
    std::array<const char*, kControllers> controllers;  // the columns, in the paper's order
    struct Row {
        const char* key;      // as in kExperimentMetrics (report_detail.hpp); no weighted RMS
        std::array<double, kControllers> values;
    };
    std::array<Row, 5> rows;
};

// The paper prints its acceleration rows (Peak and RMS of x2-dot) as bare numbers, with no
// unit (its x1 rows are in m): the report says so beside them.
inline constexpr const char* kPaperUnitsNote =
    "the paper's acceleration values are the numbers as printed (Peak/RMS x2-dot), units unstated";

// Table 4 or 5 when the experiment is `paper-exp-sin` / `paper-exp-bump` (or its road is
// named for the paper's: paper-sin, paper-sine, paper-bump); null otherwise.
const PaperTable* paper_table(const ExperimentSummary& e) noexcept;
// One of the paper's values (null: the table has no such row or controller).
const double* paper_value(const PaperTable& t, const char* key, const char* controller) noexcept;

}  // namespace suspd::daemon
