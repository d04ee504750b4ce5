#pragma once
/// @file
/// The geometric primitives the modeling core reports, in the scan file's frame F.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <limits>
#include <optional>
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

/// A sphere: centre and radius, metres in F (modeling/sphere.h: found in a curved region whose
/// quadric is an ellipsoid, refined along the sensor's rays).
struct SpherePrimitive {
  Eigen::Vector3d center_F = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};

/// A rectangular box assembled from 2 or 3 mutually perpendicular small planar faces meeting
/// along edges (modeling/boxes.h: control boxes, skids). Frame B is centred in the box with its
/// edges along x_B, y_B, z_B; size_m holds the full edge lengths along those axes. The planes
/// it was made of are replaced by the box in the model; their ids and regions are kept here.
struct BoxPrimitive {
  Eigen::Isometry3d X_FB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  /// Ids of the plane primitives that were its visible faces ("pl-3", ...): 2 or 3 of them.
  std::vector<std::string> face_ids;
  /// Their segmentation regions (quadric labels), one per face, for the pixels it explains.
  std::vector<int> face_regions;
};

/// A torus segment, a pipe elbow (modeling/torus.h: seeded from two cylinders meeting at an
/// angle, refined along the sensor's rays). Frame T: the tube's centre line is the arc of radius
/// major_radius_m in the x_T-y_T plane centred at T's origin, from angle 0 on +x_T to sweep_rad
/// counter-clockwise about +z_T; the tube's radius is minor_radius_m. The ends are open (the
/// pipes it joins continue there), as scenes' TorusSegment.
struct TorusSegmentPrimitive {
  Eigen::Isometry3d X_FT = Eigen::Isometry3d::Identity();
  double major_radius_m = 0.0;
  double minor_radius_m = 0.0;
  double sweep_rad = 0.0;  ///< (0, 2 pi]
  /// Ids of the cylinder primitives it joins ("cyl-2", "cyl-5"; the one at angle 0 first), so a
  /// pipe run reads cylinder - elbow - cylinder. Empty when it joins none.
  std::vector<std::string> joins;
};

/// A cone frustum (pipe reducer, nozzle; modeling/cone.h): axis through `axis_point_F` along
/// unit `axis_direction_F`, the axis parameter range [extent_min_m, extent_max_m] covered by the
/// fitted points (as CylinderPrimitive's), and the radius at each end of that range, linear in
/// between: radius_min_end_m at extent_min_m, radius_max_end_m at extent_max_m (both >= 0, not
/// both 0). End radii rather than apex and half-angle: they are what a scan measures and stay
/// well conditioned as the taper goes to 0 (the apex goes to infinity). It is scenes::Cone
/// exactly: centre axis_point_F + (extent_min_m + extent_max_m) / 2 axis_direction_F, z_O =
/// axis_direction_F, radius_bottom_m = radius_min_end_m, radius_top_m = radius_max_end_m,
/// length_m = extent_max_m - extent_min_m.
struct ConePrimitive {
  Eigen::Vector3d axis_point_F = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_direction_F{0, 0, 1};
  double radius_min_end_m = 0.0;
  double radius_max_end_m = 0.0;
  double extent_min_m = 0.0;
  double extent_max_m = 0.0;
  /// The radius at axis parameter t (metres from axis_point_F along axis_direction_F), linear
  /// through the two end radii (extrapolated beyond the extent; an empty extent: their mean).
  [[nodiscard]] double radiusAt(double t_m) const {
    const double length_m = extent_max_m - extent_min_m;
    if (!(length_m > 0)) return 0.5 * (radius_min_end_m + radius_max_end_m);
    return radius_min_end_m +
           (radius_max_end_m - radius_min_end_m) * (t_m - extent_min_m) / length_m;
  }
};

using PrimitiveShape =
    std::variant<PlanePrimitive, CylinderPrimitive, QuadricPrimitive, SpherePrimitive, BoxPrimitive,
                 TorusSegmentPrimitive, ConePrimitive>;

/// A compact body that can sit on a pipe line (a valve body): its centre and half-size (a
/// sphere's radius, half a box's smallest edge). nullopt for every other shape.
struct CompactBody {
  Eigen::Vector3d centre_F = Eigen::Vector3d::Zero();
  double half_size_m = 0.0;
};
inline std::optional<CompactBody> compactBody(const PrimitiveShape& shape) {
  if (const auto* s = std::get_if<SpherePrimitive>(&shape))
    return CompactBody{s->center_F, s->radius_m};
  if (const auto* b = std::get_if<BoxPrimitive>(&shape)) {
    return CompactBody{b->X_FB.translation(), 0.5 * b->size_m.minCoeff()};
  }
  return std::nullopt;
}

/// One primitive and the evidence behind it.
struct Primitive {
  std::string id;  ///< "pl-1", "cyl-3", "quad-2", "sph-1", "box-1", "tor-1", "cone-1"
  PrimitiveShape shape;
  double fit_rms_m = 0.0;  ///< RMS of the point residuals of the final fit, metres
  std::size_t point_count = 0;
  int region = -1;  ///< label of the segmented region it came from (a box: its first face's)
  /// 1-sigma uncertainties where the fit provides them (NaN when unknown).
  double sigma_radius_m = std::numeric_limits<double>::quiet_NaN();
  double sigma_axis_rad = std::numeric_limits<double>::quiet_NaN();
  double sigma_position_m = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace artisan::modeling
