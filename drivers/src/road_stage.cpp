#include "suspd/drivers/road_stage.hpp"

#include <cmath>

namespace suspd::drivers {

double RoadStage::command(double road_m) noexcept {
    clamped_ = false;
    // A non-finite command (a broken profile, a NaN from upstream) must not step the plate:
    // the drive keeps the position it was given last.
    if (!std::isfinite(road_m)) return last_;
    clamped_ = road_m < -stroke_m_ || road_m > stroke_m_;
    return road_m < -stroke_m_ ? -stroke_m_ : (road_m > stroke_m_ ? stroke_m_ : road_m);
}

}  // namespace suspd::drivers
