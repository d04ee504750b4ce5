#pragma once
/// @file
/// Ground-truth scenes: exact analytic primitives (and triangle meshes) with poses, materials
/// and roles, plus named sensor poses. Every accuracy and planning claim of Artisan is measured
/// against these. Frames: W is the world (z up); each object has its own frame O, placed by
/// X_WO; each shape is defined in O as documented on its struct. SI units throughout.
///
/// The modeling core never includes this header.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace artisan::scenes {

/// What an object is, for scoring and for exports.
enum class Role { kStructure, kPipe, kTank, kPump, kValve, kGrating, kFloor, kControlBox, kOther };

struct Material {
  double albedo = 0.5;                       ///< diffuse reflectance at the laser, [0, 1]
  Eigen::Vector3d color_rgb{0.7, 0.7, 0.7};  ///< render colour, each channel [0, 1]
};

/// A rectangle in O's xy plane, centred at O, normal +z_O. One-sided for nothing: both faces
/// are hit by rays.
struct PlanePatch {
  Eigen::Vector2d half_size_m{1.0, 1.0};
};
/// An axis-aligned box in O, centred at O.
struct Box {
  Eigen::Vector3d half_size_m{0.5, 0.5, 0.5};
};
/// A cylinder with axis z_O, centred at O, from z = -length/2 to +length/2. `capped`: closed by
/// two flat discs (a solid); otherwise an open tube (rays through the ends hit the inside).
struct Cylinder {
  double radius_m = 0.1;
  double length_m = 1.0;
  bool capped = true;
};
struct Sphere {
  double radius_m = 0.1;
};
/// A capped cone frustum with axis z_O, centred at O: radius `radius_bottom_m` at z = -length/2
/// and `radius_top_m` at z = +length/2 (either may be 0, not both). Reducers, nozzles.
struct Cone {
  double radius_bottom_m = 0.1;
  double radius_top_m = 0.05;
  double length_m = 0.2;
};
/// A segment of a torus in O's xy plane centred at O (a pipe elbow): the tube's centre line is
/// the arc of radius `major_radius_m` from angle 0 (on +x_O) to `sweep_rad` (counter-clockwise
/// about +z_O); tube radius `minor_radius_m` < major radius. Open ends (they join pipes).
struct TorusSegment {
  double major_radius_m = 0.3;
  double minor_radius_m = 0.05;
  double sweep_rad = 1.5707963267948966;
};
/// A triangle mesh loaded through assimp, vertices in O (already scaled).
struct TriangleMesh {
  std::string path;                      ///< where it was loaded from, for messages
  Eigen::Vector3d scale{1.0, 1.0, 1.0};  ///< per-axis scale applied to the file's vertices
  std::vector<Eigen::Vector3d> vertices_O;
  std::vector<Eigen::Vector3i> triangles;
};

using Shape = std::variant<PlanePatch, Box, Cylinder, Sphere, Cone, TorusSegment, TriangleMesh>;

struct Object {
  std::string name;   ///< unique within the scene, e.g. "pipe-3"
  std::string group;  ///< enclosing group path ("" at top level), e.g. "frame/story-1"
  Role role = Role::kOther;
  Material material;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  Shape shape;
};

/// A named scanner pose: X_WS maps sensor-frame coordinates to world. Sensor frame S: x_S is the
/// boresight (centre of the field of view), y_S left, z_S up.
struct SensorPose {
  std::string name;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
};

struct Scene {
  std::string name;
  std::string description;
  std::vector<Object> objects;
  std::vector<SensorPose> sensor_poses;  ///< the first is the default scan pose
};

}  // namespace artisan::scenes
