#pragma once
/// @file
/// The geometric primitives the modeling core reports, in the scan file's frame F.

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <string>
#include <variant>
#include <vector>

namespace artisan::modeling {

/// A plane n.x = d with unit n (pointing towards the sensor), plus the outline of its points.
struct PlanePrimitive {
  Eigen::Vector3d normal_F{0, 0, 1};
  double offset_m = 0.0;
  /// Outline of the supporting points projected on the plane (a convex hull, counter-clockwise
  /// seen from the normal), metres in F.
  std::vector<Eigen::Vector3d> boundary_F;
};

/// A cylinder: axis through `axis_point_F` along unit `axis_direction_F`, radius, and the axis
/// parameter range [extent_min_m, extent_max_m] covered by the fitted points.
struct CylinderPrimitive {
  Eigen::Vector3d axis_point_F = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_direction_F{0, 0, 1};
  double radius_m = 0.0;
  /// The radius derived from the algebraic quadric parameters alone (the paper's estimate),
  /// kept for comparison with the refined `radius_m`. NaN when not computed.
  double radius_quadric_m = 0.0;
  double extent_min_m = 0.0;
  double extent_max_m = 0.0;
};

/// A quadric patch that is neither a plane nor a cylinder: reported, not modelled.
/// Q(x) = x'Ax + b'x + c with coefficients in the paper's order (a..j of eq. 2).
struct QuadricPrimitive {
  Eigen::Matrix<double, 10, 1> coefficients = Eigen::Matrix<double, 10, 1>::Zero();
};

using PrimitiveShape = std::variant<PlanePrimitive, CylinderPrimitive, QuadricPrimitive>;

/// One primitive and the evidence behind it.
struct Primitive {
  std::string id;  ///< "pl-1", "cyl-3", "quad-2"
  PrimitiveShape shape;
  double fit_rms_m = 0.0;  ///< RMS of the point residuals of the final fit, metres
  std::size_t point_count = 0;
  int region = -1;  ///< label of the segmented region it came from
  /// 1-sigma uncertainties where the fit provides them (NaN when unknown).
  double sigma_radius_m = std::numeric_limits<double>::quiet_NaN();
  double sigma_axis_rad = std::numeric_limits<double>::quiet_NaN();
  double sigma_position_m = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace artisan::modeling
