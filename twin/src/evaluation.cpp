#include "artisan/twin/evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "artisan/common/error.h"

namespace artisan::twin {

EvaluationReport evaluateCylinders(const WorldModel& world, const scenes::Scene& truth,
                                   const std::vector<int>& visible_pixels_per_object,
                                   const EvaluationParams& params) {
  ARTISAN_THROW_UNLESS(params.max_axis_angle_rad > 0 && params.max_axis_angle_rad <= M_PI / 2,
                       "max_axis_angle_rad must be in (0, pi/2], got ", params.max_axis_angle_rad);
  ARTISAN_THROW_UNLESS(params.max_axis_offset_m > 0, "max_axis_offset_m must be > 0, got ",
                       params.max_axis_offset_m);
  ARTISAN_THROW_UNLESS(
      visible_pixels_per_object.empty() || visible_pixels_per_object.size() == truth.objects.size(),
      "visible pixel counts: expected one per scene object (", truth.objects.size(), "), got ",
      visible_pixels_per_object.size());
  EvaluationReport report;
  // Candidate pairs (truth, primitive, offset), then greedy one-to-one by smallest offset.
  struct Pair {
    std::size_t truth_slot;
    int primitive;
    double offset_m, angle_rad;
  };
  std::vector<Pair> pairs;
  for (std::size_t oi = 0; oi < truth.objects.size(); ++oi) {
    const scenes::Object& object = truth.objects[oi];
    const auto* cyl = std::get_if<scenes::Cylinder>(&object.shape);
    if (cyl == nullptr) continue;
    CylinderMatch match;
    match.truth_object = static_cast<int>(oi);
    match.truth_name = object.name;
    match.role = object.role;
    match.true_radius_m = cyl->radius_m;
    if (!visible_pixels_per_object.empty()) {
      match.visible_pixels = visible_pixels_per_object[oi];
      match.visible = match.visible_pixels >= params.min_visible_pixels;
    }
    const std::size_t slot = report.cylinders.size();
    report.cylinders.push_back(match);
    const Eigen::Vector3d c_W = object.X_WO.translation();
    const Eigen::Vector3d d_W = object.X_WO.linear().col(2);
    const double tolerance_m =
        std::max(params.max_axis_offset_m, params.max_axis_offset_radius_fraction * cyl->radius_m);
    for (std::size_t pi = 0; pi < world.primitives.size(); ++pi) {
      if (world.primitives[pi].status == Status::kRejected) continue;
      const auto* rec =
          std::get_if<modeling::CylinderPrimitive>(&world.primitives[pi].primitive.shape);
      if (rec == nullptr) continue;
      const double cos_angle = std::abs(rec->axis_direction_F.normalized().dot(d_W));
      const double angle = std::acos(std::clamp(cos_angle, 0.0, 1.0));
      if (angle > params.max_axis_angle_rad) continue;
      const Eigen::Vector3d mid =
          rec->axis_point_F +
          rec->axis_direction_F.normalized() * (0.5 * (rec->extent_min_m + rec->extent_max_m));
      const double along = (mid - c_W).dot(d_W);
      if (std::abs(along) > 0.5 * cyl->length_m + tolerance_m) continue;
      const double offset = ((mid - c_W) - along * d_W).norm();
      if (offset > tolerance_m) continue;
      pairs.push_back({slot, static_cast<int>(pi), offset, angle});
    }
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const Pair& a, const Pair& b) { return a.offset_m < b.offset_m; });
  std::vector<bool> primitive_used(world.primitives.size(), false);
  for (const Pair& p : pairs) {
    CylinderMatch& m = report.cylinders[p.truth_slot];
    if (m.primitive >= 0 || primitive_used[p.primitive]) continue;
    primitive_used[p.primitive] = true;
    const auto& rec =
        std::get<modeling::CylinderPrimitive>(world.primitives[p.primitive].primitive.shape);
    m.primitive = p.primitive;
    m.primitive_id = world.primitives[p.primitive].primitive.id;
    m.radius_m = rec.radius_m;
    m.radius_quadric_m = rec.radius_quadric_m;
    m.radius_error_m = rec.radius_m - m.true_radius_m;
    m.axis_angle_error_rad = p.angle_rad;
    m.axis_offset_m = p.offset_m;
  }
  for (std::size_t pi = 0; pi < world.primitives.size(); ++pi) {
    if (world.primitives[pi].status == Status::kRejected) continue;
    if (std::holds_alternative<modeling::CylinderPrimitive>(world.primitives[pi].primitive.shape) &&
        !primitive_used[pi]) {
      report.false_cylinders.push_back(static_cast<int>(pi));
    }
  }
  for (const auto& m : report.cylinders) {
    if (!m.visible) continue;
    ++report.true_cylinders_visible;
    if (m.primitive >= 0) ++report.true_cylinders_found;
  }
  return report;
}

}  // namespace artisan::twin
