#pragma once
/// @file
/// Glue to assimp: triangle meshes from OBJ/STL/PLY/glTF files. Internal to artisan_scenes.

#include <filesystem>

#include "artisan/scenes/scene.h"

namespace artisan::scenes::internal {

/// Loads every mesh of the file, with the file's node transforms applied and the per-axis
/// `scale` after them, as one triangle soup in the file's frame. Throws artisan::Error (naming
/// the file and assimp's reason) when the file is missing, unreadable, or holds no triangles.
TriangleMesh importMesh(const std::filesystem::path& file, const Eigen::Vector3d& scale);

}  // namespace artisan::scenes::internal
