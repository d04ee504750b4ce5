#pragma once
/// @file
/// The Artisan scene file (YAML, `format: artisan-scene`, `version: 1`): reading, writing and
/// finding bundled scenes. The format is documented in docs/scene-format.md. All bad input
/// throws artisan::Error with a one-line message naming the file, the line:column (or key) and
/// the problem.

#include <filesystem>
#include <string>
#include <vector>

#include "artisan/scenes/scene.h"

namespace artisan::scenes {

/// The scene file version this build reads and writes.
inline constexpr int kSceneFormatVersion = 1;

/// Size limits on a scene: a scene past them is refused with a message naming the limit, so a
/// hostile or mistaken file cannot make the scanner or the truth check allocate without bound.
struct SceneLimits {
  /// Largest scene file, bytes. Default 64 MiB (the IODOX cell is 120 kB).
  std::size_t max_file_bytes = std::size_t{64} << 20;
  /// Most objects. Default 100,000 (a cell of 310 objects is typical).
  std::size_t max_objects = 100'000;
  /// Most mesh triangles over all mesh objects. Default 20 million.
  std::size_t max_mesh_triangles = 20'000'000;
};

/// Reads a scene file. Meshes are loaded through assimp relative to the file's directory.
/// Groups are flattened: each Object gets its group path and its composed pose X_WO.
Scene loadScene(const std::filesystem::path& path, const SceneLimits& limits = {});

/// Parses scene text; `origin` names the text in messages and is the directory against which
/// mesh paths are resolved (its parent directory).
Scene parseScene(const std::string& yaml_text, const std::filesystem::path& origin,
                 const SceneLimits& limits = {});

/// Writes a scene file (to a temporary file beside `path`, then renamed over it). Objects are
/// written in world poses under groups rebuilt from their group paths; mesh paths are written
/// relative to the new file's directory. loadScene(saveScene(s)) reproduces s up to the
/// last-bit rounding of roll-pitch-yaw angles.
void saveScene(const Scene& scene, const std::filesystem::path& path);

/// The scene as file text (what saveScene writes); mesh paths relative to `directory`.
std::string sceneToYaml(const Scene& scene, const std::filesystem::path& directory);

/// "structure", "pipe", "tank", "pump", "valve", "grating", "floor", "control_box", "other".
std::string toString(Role role);
/// Inverse of toString; throws artisan::Error listing the valid names.
Role roleFromString(const std::string& name);
/// "plane_patch", "box", "cylinder", "sphere", "cone", "torus_segment", "mesh".
std::string shapeTypeName(const Shape& shape);

/// A pose for a sensor at p_WS looking at p_W_target: x_S toward the target, y_S horizontal to
/// the left, z_S up (as far as the view direction allows). Throws if the two points coincide
/// or the view direction is vertical.
Eigen::Isometry3d lookAt(const Eigen::Vector3d& p_WS, const Eigen::Vector3d& p_W_target);

/// Roll-pitch-yaw (fixed axes x, y, z; R = Rz(yaw) Ry(pitch) Rx(roll)) to a rotation and back.
Eigen::Matrix3d rotationFromRpy(const Eigen::Vector3d& rpy_rad);
Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& R);

/// The named sensor pose; an empty name gives the default (first) pose. Throws if the scene has
/// none or the name is unknown (listing the names it has).
const SensorPose& findSensorPose(const Scene& scene, const std::string& name = "");

/// A scene file shipped in the checkout: <source_dir>/scenes/<dir>/<name>.yaml.
struct BundledScene {
  std::string name;  ///< the file's stem, e.g. "iodox", "testbed", "testbed-paper-radii"
  std::filesystem::path path;
};
/// All bundled scenes, sorted by name.
std::vector<BundledScene> bundledScenes(const std::filesystem::path& source_dir);

/// Maps a bundled scene name ("iodox", "testbed", ...) or a path to an existing scene file to
/// the file. Throws listing the bundled names when neither matches.
std::filesystem::path resolveScene(const std::string& name_or_path,
                                   const std::filesystem::path& source_dir);

}  // namespace artisan::scenes
