#include "internal/mesh_import.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>

#include "artisan/common/error.h"

namespace artisan::scenes::internal {
namespace {

void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
             const Eigen::Vector3d& scale, TriangleMesh& out) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int base = static_cast<int>(out.vertices_O.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = transform * mesh.mVertices[v];
      out.vertices_O.emplace_back(scale.x() * p.x, scale.y() * p.y, scale.z() * p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      out.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                 base + static_cast<int>(face.mIndices[1]),
                                 base + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    collect(scene, *node.mChildren[c], transform, scale, out);
}

}  // namespace

TriangleMesh importMesh(const std::filesystem::path& file, const Eigen::Vector3d& scale) {
  ARTISAN_THROW_UNLESS(std::filesystem::is_regular_file(file), file.string(),
                       ": mesh file does not exist");
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                           aiProcess_SortByPType | aiProcess_ValidateDataStructure);
  ARTISAN_THROW_UNLESS(scene != nullptr && scene->mRootNode != nullptr, file.string(),
                       ": assimp cannot read the mesh: ", importer.GetErrorString());
  TriangleMesh mesh;
  mesh.path = file.string();
  mesh.scale = scale;
  collect(*scene, *scene->mRootNode, aiMatrix4x4(), scale, mesh);
  ARTISAN_THROW_UNLESS(!mesh.triangles.empty(), file.string(), ": mesh file has no triangles");
  return mesh;
}

}  // namespace artisan::scenes::internal
