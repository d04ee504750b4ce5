// Fuzzes the world model reader (artisan::twin::worldFromJsonString, behind loadWorld and
// `artisan export/plan/render/eval`): any text either gives a world whose numbers are finite
// and which survives a write/read round trip, or throws artisan::Error. A nlohmann::json
// exception or any other escaping exception is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>

#include "artisan/common/error.h"
#include "artisan/twin/world_model.h"

namespace {

void checkPrimitive(const artisan::modeling::Primitive& p) {
  using artisan::modeling::CylinderPrimitive;
  using artisan::modeling::PlanePrimitive;
  ARTISAN_DEMAND(!p.id.empty());
  ARTISAN_DEMAND(std::isfinite(p.fit_rms_m) && p.fit_rms_m >= 0);
  if (const auto* cyl = std::get_if<CylinderPrimitive>(&p.shape)) {
    ARTISAN_DEMAND(std::isfinite(cyl->radius_m) && cyl->radius_m > 0);
    ARTISAN_DEMAND(cyl->axis_point_F.allFinite());
    ARTISAN_DEMAND(std::abs(cyl->axis_direction_F.norm() - 1.0) < 1e-9);
    ARTISAN_DEMAND(cyl->extent_min_m <= cyl->extent_max_m);
  } else if (const auto* plane = std::get_if<PlanePrimitive>(&p.shape)) {
    ARTISAN_DEMAND(std::abs(plane->normal_F.norm() - 1.0) < 1e-9);
    ARTISAN_DEMAND(std::isfinite(plane->offset_m));
  } else if (const auto* sphere = std::get_if<artisan::modeling::SpherePrimitive>(&p.shape)) {
    ARTISAN_DEMAND(sphere->center_F.allFinite());
    ARTISAN_DEMAND(std::isfinite(sphere->radius_m) && sphere->radius_m > 0);
  } else if (const auto* box = std::get_if<artisan::modeling::BoxPrimitive>(&p.shape)) {
    ARTISAN_DEMAND(box->X_FB.matrix().allFinite());
    ARTISAN_DEMAND(box->size_m.allFinite() && box->size_m.minCoeff() > 0);
    const Eigen::Matrix3d R = box->X_FB.linear();
    ARTISAN_DEMAND((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-9);
  } else if (const auto* torus = std::get_if<artisan::modeling::TorusSegmentPrimitive>(&p.shape)) {
    ARTISAN_DEMAND(torus->X_FT.matrix().allFinite());
    ARTISAN_DEMAND(torus->minor_radius_m > 0 && torus->major_radius_m > torus->minor_radius_m);
    ARTISAN_DEMAND(torus->sweep_rad > 0 && torus->sweep_rad <= 2 * M_PI + 1e-9);
    const Eigen::Matrix3d R = torus->X_FT.linear();
    ARTISAN_DEMAND((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-9);
  } else if (const auto* cone = std::get_if<artisan::modeling::ConePrimitive>(&p.shape)) {
    ARTISAN_DEMAND(cone->axis_point_F.allFinite());
    ARTISAN_DEMAND(std::abs(cone->axis_direction_F.norm() - 1.0) < 1e-9);
    ARTISAN_DEMAND(cone->extent_min_m <= cone->extent_max_m);
    ARTISAN_DEMAND(cone->radius_min_end_m >= 0 && cone->radius_max_end_m >= 0);
    ARTISAN_DEMAND(cone->radius_min_end_m + cone->radius_max_end_m > 0);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  artisan::twin::WorldModel world;
  try {
    world = artisan::twin::worldFromJsonString(text, "fuzz.json");
  } catch (const artisan::Error&) {
    return 0;  // bad input, reported as it should be
  }
  for (const auto& wp : world.primitives) checkPrimitive(wp.primitive);
  // What was accepted is written back and must read back (saveWorld then loadWorld).
  const std::string again = artisan::twin::worldToJsonString(world);
  const artisan::twin::WorldModel reread = artisan::twin::worldFromJsonString(again, "again.json");
  ARTISAN_DEMAND(reread.primitives.size() == world.primitives.size());
  return 0;
}
