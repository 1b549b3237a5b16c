// The paper's Tables 4 and 5, as printed (Section 5.2).
#include <cstring>
#include <string_view>

#include "suspd/offline/report_paper.hpp"

namespace suspd::daemon {

namespace {

constexpr PaperTable kTable4{"Table 4",
                             "sin road, 0.01 m at 0.5 Hz",
                             "paper-exp-sin",
                             {"passive", "smc", "smc-ndob"},
                             {{{"peak_acc", {0.0572, 0.0148, 0.0073}},
                               {"rms_acc", {0.0055, 0.0037, 0.0031}},
                               {"peak_x1", {0.0106, 0.0087, 0.0040}},
                               {"peak_rsd", {0.0975, 0.1352, 0.2508}},
                               {"peak_rtf", {0.3584, 0.5199, 0.4628}}}}};

constexpr PaperTable kTable5{"Table 5",
                             "bump road compressed to 0.01 m",
                             "paper-exp-bump",
                             {"passive", "smc", "smc-ndob"},
                             {{{"peak_acc", {0.0491, 0.0100, 0.0088}},
                               {"rms_acc", {0.0053, 0.0035, 0.0031}},
                               {"peak_x1", {0.0098, 0.0086, 0.0058}},
                               {"peak_rsd", {0.0416, 0.1669, 0.1568}},
                               {"peak_rtf", {0.2720, 0.2786, 0.3153}}}}};

}  // namespace

const PaperTable* paper_table(const ExperimentSummary& e) noexcept {
    const std::string_view name = e.name, road = e.road;
    if (name == kTable4.experiment || road == "paper-sin" || road == "paper-sine") return &kTable4;
    if (name == kTable5.experiment || road == "paper-bump") return &kTable5;
    return nullptr;
}

const double* paper_value(const PaperTable& t, const char* key, const char* controller) noexcept {
    for (const PaperTable::Row& r : t.rows) {
        if (std::strcmp(r.key, key) != 0) continue;
        for (std::size_t c = 0; c < PaperTable::kControllers; ++c)
            if (std::strcmp(t.controllers[c], controller) == 0) return &r.values[c];
    }
    return nullptr;
}

}  // namespace suspd::daemon
