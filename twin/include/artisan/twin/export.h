#pragma once
/// @file
/// Exports of the world model for simulators: URDF, SDF, MJCF (MuJoCo) and triangle meshes
/// through assimp (OBJ, STL, PLY, glTF 2 by file extension). Every export is written atomically.
/// All of them describe the same solids (twin/solids.h), so they agree with the collision world.

#include <filesystem>
#include <string>

#include "artisan/twin/solids.h"
#include "artisan/twin/world_model.h"

namespace artisan::twin {

struct ExportParams {
  SolidParams solids;
  std::string model_name = "artisan_world";
  /// Segments around a cylinder in mesh exports (>= 8).
  int cylinder_segments = 32;
  /// Torus segments (elbows) have no native shape in URDF, SDF or MJCF: they are referenced as
  /// binary STL meshes (in their own frame, tessellated with cylinder_segments) named
  /// torus_mesh_prefix + id + ".stl", relative to the exported file. exportUrdf, exportSdf and
  /// exportMjcf write those files beside the exported one, with the prefix "<stem>." when this
  /// is empty (the to* functions then use "<model_name>.").
  std::string torus_mesh_prefix;
};

std::string toUrdf(const WorldModel& world, const ExportParams& params = {});
std::string toSdf(const WorldModel& world, const ExportParams& params = {});
std::string toMjcf(const WorldModel& world, const ExportParams& params = {});

void exportUrdf(const WorldModel& world, const std::filesystem::path& path,
                const ExportParams& params = {});
void exportSdf(const WorldModel& world, const std::filesystem::path& path,
               const ExportParams& params = {});
void exportMjcf(const WorldModel& world, const std::filesystem::path& path,
                const ExportParams& params = {});
/// The torus-segment mesh file names the URDF/SDF/MJCF exports refer to, per solid id.
std::string torusMeshFile(const std::string& id, const ExportParams& params);
/// Format from the extension: .obj .stl .ply .gltf .glb; anything else throws.
void exportMesh(const WorldModel& world, const std::filesystem::path& path,
                const ExportParams& params = {});

/// A triangle soup of the world's solids (used by mesh export and renders), frame W.
struct TriangleSoup {
  std::vector<Eigen::Vector3d> vertices_W;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<int> solid_index;  ///< per triangle: index into the solids it came from
};
TriangleSoup tessellate(const std::vector<Solid>& solids, int cylinder_segments);

}  // namespace artisan::twin
