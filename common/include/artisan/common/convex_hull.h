#pragma once
/// @file
/// 2-D convex hull, shared by the modeling core (plane outlines, fusion) and the twin (slabs).

#include <Eigen/Core>
#include <algorithm>
#include <vector>

namespace artisan {

/// Convex hull of 2-D points (Andrew's monotone chain), counter-clockwise, without collinear
/// points. Fewer than 3 points come back sorted, as they are.
inline std::vector<Eigen::Vector2d> convexHull2d(std::vector<Eigen::Vector2d> points) {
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

/// Whether q is inside or on a convex polygon (either orientation, at least 3 vertices): on
/// one side of, or on, every edge.
inline bool insideConvexPolygon2d(const std::vector<Eigen::Vector2d>& polygon,
                                  const Eigen::Vector2d& q) {
  int side = 0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Eigen::Vector2d& a = polygon[k];
    const Eigen::Vector2d& b = polygon[(k + 1) % polygon.size()];
    const double cross = (b - a).x() * (q - a).y() - (b - a).y() * (q - a).x();
    const int s = cross > 0 ? 1 : (cross < 0 ? -1 : 0);
    if (s != 0 && side != 0 && s != side) return false;
    if (s != 0) side = s;
  }
  return true;
}

}  // namespace artisan
