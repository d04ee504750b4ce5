#pragma once
/// @file
/// Small geometry helpers shared by twin's sources (internal: not installed, not public).

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <vector>

#include "artisan/common/convex_hull.h"

namespace artisan::twin::internal {

/// A rotation whose z axis is the unit vector `z_W`.
inline Eigen::Matrix3d frameWithZ(const Eigen::Vector3d& z_W) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), z_W).toRotationMatrix();
}

struct Rectangle2 {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis_u = Eigen::Vector2d::UnitX();  ///< unit; the other axis is its left normal
  Eigen::Vector2d size = Eigen::Vector2d::Zero();     ///< full sizes along axis_u, its normal
};

/// Minimum-area enclosing rectangle of a convex polygon: one side is collinear with a hull edge
/// (Freeman and Shapira 1975), so trying every edge direction is exact.
inline Rectangle2 minimumAreaRectangle(const std::vector<Eigen::Vector2d>& hull) {
  Rectangle2 best;
  double best_area = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d edge = hull[(i + 1) % hull.size()] - hull[i];
    if (edge.norm() == 0.0) continue;
    const Eigen::Vector2d u = edge.normalized();
    const Eigen::Vector2d v(-u.y(), u.x());
    double u0 = std::numeric_limits<double>::infinity(), u1 = -u0, v0 = u0, v1 = -u0;
    for (const auto& p : hull) {
      u0 = std::min(u0, p.dot(u));
      u1 = std::max(u1, p.dot(u));
      v0 = std::min(v0, p.dot(v));
      v1 = std::max(v1, p.dot(v));
    }
    const double area = (u1 - u0) * (v1 - v0);
    if (area < best_area) {
      best_area = area;
      best.axis_u = u;
      best.size = {u1 - u0, v1 - v0};
      best.center = 0.5 * (u0 + u1) * u + 0.5 * (v0 + v1) * v;
    }
  }
  return best;
}

}  // namespace artisan::twin::internal
