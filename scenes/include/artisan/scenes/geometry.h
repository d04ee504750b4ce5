#pragma once
/// @file
/// Exact ground-truth geometry queries on scenes: ray intersection (used by sensorsim) and
/// signed distance (used by planning's truth check and by tests). No tessellation of analytic
/// shapes anywhere here.

#include <Eigen/Geometry>
#include <optional>

#include "artisan/scenes/scene.h"

namespace artisan::scenes {

/// A ray origin + t * direction, t >= 0; `direction` must be unit length.
struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
};

/// The first intersection of a ray with a shape, in the frame the ray was given in.
struct ShapeHit {
  double t = 0.0;                                     ///< ray parameter (metres along a unit ray)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit surface normal, facing the ray
};

/// First hit of `ray_O` (in the shape's frame O) with t in [t_min, t_max], or nullopt.
/// Exact (closed form or a polynomial root refined to 1e-9 m for the torus); a ray that grazes
/// a surface tangentially counts as a hit at the tangent point.
std::optional<ShapeHit> intersectShape(const Shape& shape, const Ray& ray_O, double t_min,
                                       double t_max);

/// Euclidean distance from p_O to the shape's surface, negative inside solids (box, capped
/// cylinder, sphere, cone). Shapes without an inside (plane patch, open tube, torus segment
/// with open ends, triangle mesh) give the unsigned distance to their surface, except that the
/// torus segment is negative inside its tube. Exact: |value| is the true distance.
double signedDistance(const Shape& shape, const Eigen::Vector3d& p_O);

/// Which surface of `shape` the surface point p_O lies on, for ground-truth surface labels
/// (Hoover et al. 1996 score segmentations against surfaces, not objects: a box seen at an
/// angle shows two or three faces, each a region of its own):
/// - box: 2 a + (p_O[a] < 0) for the axis a of the face (0 +x, 1 -x, 2 +y, 3 -y, 4 +z, 5 -z);
/// - capped cylinder and cone: 0 the side, 1 the cap at +z_O, 2 the cap at -z_O;
/// - sphere, plane patch, open cylinder, torus segment, triangle mesh: 0 (one surface).
/// At most kMaxSurfacesPerShape - 1.
int surfaceIndex(const Shape& shape, const Eigen::Vector3d& p_O);
inline constexpr int kMaxSurfacesPerShape = 8;

/// Axis-aligned bounds of the shape in O.
Eigen::AlignedBox3d localBounds(const Shape& shape);
/// Axis-aligned bounds of an object in W.
Eigen::AlignedBox3d worldBounds(const Object& object);

/// The first hit of a ray with a whole scene (brute force over objects with bounds culling:
/// the reference that sensorsim's accelerated caster is tested against).
struct SceneHit {
  double t = 0.0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();
  int object_index = -1;
};
std::optional<SceneHit> intersectScene(const Scene& scene, const Ray& ray_W, double t_min,
                                       double t_max);

/// Signed distance from p_W to the nearest object of the scene (minimum over objects), and
/// which object that is (index into scene.objects, -1 for an empty scene with +inf distance).
struct SceneDistance {
  double distance_m = 0.0;
  int object_index = -1;
};
SceneDistance signedDistance(const Scene& scene, const Eigen::Vector3d& p_W);

}  // namespace artisan::scenes
