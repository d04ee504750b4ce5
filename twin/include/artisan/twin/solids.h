#pragma once
/// @file
/// Solid shapes for the world model's primitives: what collision worlds, physics worlds,
/// exporters and renders all share. A plane becomes a thin box over the rectangle that bounds
/// its outline; a cylinder becomes a capped cylinder over its extent.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "artisan/twin/world_model.h"

namespace artisan::twin {

struct SolidParams {
  /// Thickness given to planar patches, metres (> 0). The slab lies behind the observed
  /// surface (away from the sensor, along -normal), so the visible face stays where it was seen.
  double plane_thickness_m = 0.02;
  /// Added to every radius and to each side of a plane slab, metres (>= 0).
  double inflation_m = 0.0;
  /// Include primitives whose status is candidate (accepted are always in, rejected never).
  bool include_candidates = true;
};

/// A box or capped cylinder in frame W. Geometry frame G: box centred at G with edges along G's
/// axes; cylinder centred at G with its axis along z_G.
struct Solid {
  enum class Kind { kBox, kCylinder };
  Kind kind = Kind::kBox;
  std::string id;  ///< the primitive's id
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();  ///< full edge lengths (kBox)
  double radius_m = 0.0;                                 ///< kCylinder
  double length_m = 0.0;                                 ///< kCylinder
};

/// The solids of a world model. Planes without a usable outline (fewer than 3 boundary points
/// or zero area) and quadric patches are skipped (they have no solid form).
std::vector<Solid> worldSolids(const WorldModel& world, const SolidParams& params = {});

}  // namespace artisan::twin
