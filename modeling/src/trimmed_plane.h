#pragma once
/// @file
/// The plane that explains most of a region's points once its stray points are trimmed
/// (internal to the modeling library: extraction's planes and boxes' faces).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <optional>
#include <vector>

#include "artisan/common/convex_hull.h"
#include "artisan/modeling/moments.h"
#include "artisan/modeling/primitive.h"

namespace artisan::modeling::detail {

struct TrimmedPlane {
  PlanePrimitive plane;  ///< normal towards the sensor; outline: the inliers' convex hull
  std::size_t inliers = 0;
  double inlier_rms_m = 0.0;
};

/// Three rounds of least squares, each on the points within 3 vertex sigmas of the last round's
/// plane. nullopt unless at least `min_inlier_fraction` of the points are inliers, their RMS is
/// within `max_rms_sigma` vertex sigmas and their outline has an area (3 hull vertices).
inline std::optional<TrimmedPlane> trimmedPlane(const std::vector<Eigen::Vector3d>& pts,
                                                const Eigen::Vector3d& p_FS, double vertex_sigma_m,
                                                std::size_t min_points, double min_inlier_fraction,
                                                double max_rms_sigma) {
  if (pts.size() < std::max<std::size_t>(min_points, 3)) return std::nullopt;
  std::vector<bool> in(pts.size(), true);
  PlaneFit fit;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::size_t kept = pts.size();
  for (int round = 0; round < 3; ++round) {
    PlaneMoments pm;
    const Eigen::Vector3d first = pts.front();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (in[i]) pm.add(pts[i] - first);
    }
    if (pm.w < 3) return std::nullopt;
    fit = pm.fit();
    mean = pm.s / pm.w + first;
    kept = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      in[i] = std::abs(fit.normal_F.dot(pts[i] - mean)) <= 3.0 * vertex_sigma_m;
      kept += in[i] ? 1 : 0;
    }
  }
  if (static_cast<double>(kept) < min_inlier_fraction * static_cast<double>(pts.size())) {
    return std::nullopt;
  }
  double ss = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (in[i]) ss += std::pow(fit.normal_F.dot(pts[i] - mean), 2);
  }
  TrimmedPlane out;
  out.inliers = kept;
  out.inlier_rms_m = std::sqrt(ss / static_cast<double>(std::max<std::size_t>(kept, 1)));
  if (out.inlier_rms_m > max_rms_sigma * vertex_sigma_m) return std::nullopt;
  PlanePrimitive& plane = out.plane;
  plane.normal_F = fit.normal_F.dot(p_FS - mean) < 0 ? Eigen::Vector3d(-fit.normal_F)
                                                     : Eigen::Vector3d(fit.normal_F);
  plane.offset_m = plane.normal_F.dot(mean);
  const Eigen::Vector3d e1 = plane.normal_F.unitOrthogonal();
  const Eigen::Vector3d e2 = plane.normal_F.cross(e1);
  std::vector<Eigen::Vector2d> uv;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (in[i]) uv.emplace_back((pts[i] - mean).dot(e1), (pts[i] - mean).dot(e2));
  }
  for (const auto& h : convexHull2d(std::move(uv)))
    plane.boundary_F.push_back(mean + h.x() * e1 + h.y() * e2);
  if (plane.boundary_F.size() < 3) return std::nullopt;
  return out;
}

}  // namespace artisan::modeling::detail
