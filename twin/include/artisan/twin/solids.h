#pragma once
/// @file
/// Solid shapes for the world model's primitives: the one conversion that collision worlds,
/// physics worlds, exporters and renders all share, so they all describe the same obstacles.
/// A plane becomes a slab over the minimum-area rectangle enclosing its outline; a cylinder
/// becomes a capped cylinder over its extent; a sphere a sphere; a box the box itself; a torus
/// segment (an elbow) the torus segment, tessellated where a consumer needs triangles; a cone a
/// capped frustum over its extent (scenes::Cone's convention).

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "artisan/twin/world_model.h"

namespace artisan::twin {

struct SolidParams {
  /// Thickness given to planar patches, metres (> 0). The slab lies behind the observed
  /// surface (away from the sensor, along -normal), so the visible face stays where it was seen.
  double plane_thickness_m = 0.02;
  /// Safety margin, metres (>= 0): added to every radius, to both ends of a cylinder, to each
  /// side of a plane's rectangle and in front of its observed face.
  double inflation_m = 0.0;
  /// Cylinders grow by this many sigmas of their fitted radius (>= 0; 0 when sigma is unknown).
  double radius_sigma_factor = 0.0;
  /// Which statuses become solids.
  bool include_accepted = true;
  bool include_candidates = true;
  bool include_rejected = false;
};

/// A box, capped cylinder or sphere in frame W. Geometry frame G: box centred at G with edges
/// along G's axes; cylinder centred at G with its axis along z_G; sphere centred at G; torus
/// segment with G = the primitive's frame T (centre line: the arc of major_radius_m in the
/// x_G-y_G plane from +x_G through sweep_rad about +z_G; tube radius radius_m; open ends);
/// frustum centred at G with its axis along z_G, radius_m at z_G = -length/2 and radius_top_m
/// at +length/2.
struct Solid {
  enum class Kind { kBox, kCylinder, kSphere, kTorus, kFrustum };
  Kind kind = Kind::kBox;
  std::string id;  ///< the primitive's id
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();  ///< full edge lengths (kBox)
  double radius_m = 0.0;                                 ///< kCylinder, kSphere
  double length_m = 0.0;                                 ///< kCylinder, kFrustum
  double major_radius_m = 0.0;                           ///< kTorus
  double sweep_rad = 0.0;                                ///< kTorus
  double radius_top_m = 0.0;  ///< kFrustum: the radius at z_G = +length/2 (radius_m: at -length/2)
};

/// The vertices, in G, of a convex polytope for a kFrustum solid: two regular `segments`-gons
/// at z_G = -+length/2. `circumscribed`: the polygons circumscribe the rims (radius / cos(pi /
/// segments)), so the polytope contains the frustum (collision and physics, conservative);
/// otherwise they are inscribed (display, as tessellated cylinders are). Vertex 2i is on the
/// bottom rim at angle 2 pi i / segments, 2i + 1 above it on the top rim (a rim of radius 0 is
/// one repeated apex point). Throws artisan::Error unless segments >= 3 and kind is kFrustum.
std::vector<Eigen::Vector3d> frustumVertices_G(const Solid& solid, int segments,
                                               bool circumscribed);

/// The solids of a world model, in primitive order. Quadric patches have no solid form and are
/// skipped. Throws artisan::Error naming the primitive for geometry no solid can be made of:
/// non-finite values, a non-unit axis or normal, a cylinder with radius <= 0 or an empty
/// extent, a plane with fewer than 3 boundary points or a collinear boundary, a sphere with
/// radius <= 0, a box with a size <= 0 or a non-rotation orientation, a torus segment with
/// radii <= 0, minor >= major, a sweep outside (0, 2 pi] or a non-rotation orientation, a cone
/// with a negative end radius, both end radii 0 or an empty extent.
std::vector<Solid> worldSolids(const WorldModel& world, const SolidParams& params = {});

}  // namespace artisan::twin
