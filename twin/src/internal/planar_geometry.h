#pragma once
/// @file
/// Small geometry helpers shared by twin's sources (internal: not installed, not public).

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <vector>

namespace artisan::twin::internal {

/// A rotation whose z axis is the unit vector `z_W`.
inline Eigen::Matrix3d frameWithZ(const Eigen::Vector3d& z_W) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), z_W).toRotationMatrix();
}

/// Convex hull of 2-D points (Andrew's monotone chain), counter-clockwise, no collinear points.
inline std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (points.size() < 3) return points;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (const auto& p : points) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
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
