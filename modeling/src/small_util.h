#pragma once
/// @file
/// Small helpers shared by the modeling library's sources (internal, not installed).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <string>

namespace artisan::modeling::detail {

/// A value with 3 significant digits, for result reasons ("rms 0.0123 m").
inline std::string format(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

/// Any unit vector perpendicular to `a` (a need not be unit; nonzero).
inline Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& a) {
  const Eigen::Vector3d t =
      std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return a.cross(t).normalized();
}

}  // namespace artisan::modeling::detail
