#pragma once
/// @file
/// The twin's collision world: the world model's primitives as FCL 0.7 collision objects in a
/// dynamic AABB tree, queried with capsules (the shape every robot link is enclosed by, see
/// planning/robot_model.h). The public interface speaks Artisan and Eigen types only; the FCL
/// glue lives in collision_world.cpp.
///
/// Frame W is the world model's frame (the frame of the scans it came from). SI units.
///
/// Obstacle geometry, from each primitive:
///  - cylinder: an fcl::Cylinder along the fitted axis over the fitted extent, its radius
///    inflated by `safety_margin_m + radius_sigma_factor * sigma_radius_m` (sigma NaN counts as
///    0) and its length by `safety_margin_m` at both ends;
///  - plane: a box whose front face lies `safety_margin_m` in front of the fitted surface (on the
///    normal side, which faces the sensor) and which extends `plane_thickness_m` behind it, over
///    the minimum-area rectangle on the plane that encloses the boundary polygon, grown by
///    `safety_margin_m` on each side. A plane without a boundary (< 3 points) is bad input.
///  - quadric patches are not modelled and are skipped (counted in `skipped_quadrics`).
/// Touching counts as collision (FCL's contact test: distance <= 0).

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "artisan/twin/world_model.h"

namespace artisan::twin {

/// A capsule in W: all points within `radius_m` of the segment p_A_W..p_B_W. p_A_W == p_B_W is a
/// sphere.
struct Capsule {
  Eigen::Vector3d p_A_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_B_W = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};

struct CollisionWorldParams {
  bool include_accepted = true;
  bool include_candidates = true;
  bool include_rejected = false;
  /// Added around every obstacle, metres, >= 0.
  double safety_margin_m = 0.0;
  /// Multiple of each cylinder's 1-sigma radius uncertainty added to its radius, >= 0.
  double radius_sigma_factor = 0.0;
  /// Depth of the box behind a fitted plane, metres, > 0 (a wall seen from one side).
  double plane_thickness_m = 0.05;
};

/// kPlaneBox: a box, the slab of a plane or a box primitive; kSphere: a sphere primitive.
/// kTorus: a torus segment primitive, as a triangle BVH; kFrustum: a cone primitive (a convex
/// polytope circumscribing the frustum).
enum class ObstacleKind { kCylinder, kPlaneBox, kScanPoint, kSphere, kTorus, kFrustum };

/// One obstacle as built (after inflation), for reports and renders.
struct ObstacleInfo {
  std::string id;  ///< the primitive id
  ObstacleKind kind = ObstacleKind::kCylinder;
  Eigen::Matrix4d X_WO = Eigen::Matrix4d::Identity();  ///< obstacle frame: centre, axis z_O
  /// Box: full sizes along x_O, y_O, z_O. Cylinder: (radius, radius, length). Sphere and scan
  /// point: (radius, radius, radius). Torus: (major radius, minor radius, sweep in radians).
  /// Frustum: (radius at -length/2, radius at +length/2, length).
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
};

/// The first contact found between a set of capsules and the world.
struct Contact {
  std::size_t capsule_index = 0;
  std::string obstacle_id;
};

struct DistanceResult {
  /// Minimum distance between any capsule and any obstacle, metres; 0 when in contact
  /// (penetration depth is not computed); +inf for an empty world or no capsules.
  double distance_m = 0.0;
  bool in_contact = false;
  std::size_t capsule_index = 0;  ///< which capsule attains it (valid when finite)
  std::string obstacle_id;        ///< which obstacle attains it (valid when finite)
  Eigen::Vector3d p_capsule_W = Eigen::Vector3d::Zero();   ///< nearest point on the capsule
  Eigen::Vector3d p_obstacle_W = Eigen::Vector3d::Zero();  ///< nearest point on the obstacle
};

/// Obstacles in an FCL dynamic AABB tree. Move-only. Queries are const and may run
/// concurrently from several threads (FCL's manager queries do not modify it).
class CollisionWorld {
 public:
  CollisionWorld();
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  std::size_t size() const;
  const std::vector<ObstacleInfo>& obstacles() const;
  /// Quadric primitives that were present but not modelled.
  std::size_t skippedQuadrics() const;

  /// The first capsule (lowest index) in contact with any obstacle and that obstacle, or none.
  std::optional<Contact> firstContact(std::span<const Capsule> capsules) const;
  bool collides(std::span<const Capsule> capsules) const {
    return firstContact(capsules).has_value();
  }
  DistanceResult minimumDistance(std::span<const Capsule> capsules) const;

 private:
  struct Impl;
  friend CollisionWorld buildCollisionWorld(const WorldModel&, const CollisionWorldParams&,
                                            const std::vector<Eigen::Vector3d>&, double);
  std::unique_ptr<Impl> impl_;
};

/// Builds the collision world from the world model's primitives selected by status. Throws
/// artisan::Error naming the primitive on bad geometry (non-unit normal or axis, radius <= 0,
/// empty extent, plane boundary with < 3 points, NaN) or bad params.
CollisionWorld buildCollisionWorld(const WorldModel& world, const CollisionWorldParams& params);

/// The same, plus a sphere of `point_radius_m` (> 0, plus the safety margin) around each of
/// `p_W_points`: scan returns that no primitive explains (modeling/unexplained.h), so that a
/// surface the sensor saw but the model missed is never free space. Their ids are "scan-point".
CollisionWorld buildCollisionWorld(const WorldModel& world, const CollisionWorldParams& params,
                                   const std::vector<Eigen::Vector3d>& p_W_points,
                                   double point_radius_m);

/// Exact distance between two capsules (segment-segment distance minus radii; negative when
/// they overlap). Used for self-collision, where FCL is not needed.
double capsuleDistance(const Capsule& a, const Capsule& b);

}  // namespace artisan::twin
