#include "artisan/twin/export.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <assimp/Importer.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "../test_files.h"
#include "artisan/common/error.h"

namespace artisan::twin {
namespace {

WorldModel pipeAndWall() {
  WorldModel world;
  WorldPrimitive cyl;
  cyl.primitive.id = "cyl-1";
  modeling::CylinderPrimitive c;
  c.axis_point_F = {2.0, 0.0, 1.0};
  c.axis_direction_F = {0.0, 1.0, 0.0};
  c.radius_m = 0.1;
  c.extent_min_m = -1.0;
  c.extent_max_m = 1.0;
  cyl.primitive.shape = c;
  world.primitives.push_back(cyl);
  WorldPrimitive wall;
  wall.primitive.id = "pl-1";
  modeling::PlanePrimitive p;
  p.normal_F = {-1, 0, 0};  // faces a sensor at the origin
  p.offset_m = -4.0;        // the plane x = 4
  p.boundary_F = {{4, -2, 0}, {4, 2, 0}, {4, 2, 3}, {4, -2, 3}};
  wall.primitive.shape = p;
  world.primitives.push_back(wall);
  WorldPrimitive rejected = cyl;
  rejected.primitive.id = "cyl-2";
  rejected.status = Status::kRejected;
  world.primitives.push_back(rejected);
  return world;
}

TEST(Solids, PlaneBecomesASlabBehindTheSurface) {
  const auto solids = worldSolids(pipeAndWall());
  ASSERT_EQ(solids.size(), 2u) << "the rejected cylinder is left out";
  const Solid& wall = solids[1];
  ASSERT_EQ(wall.kind, Solid::Kind::kBox);
  constexpr double kTol = 1e-9;
  // The slab's visible face is the observed surface x = 4; the slab extends to x = 4.02.
  EXPECT_NEAR(wall.X_WG.translation().x(), 4.01, kTol);
  EXPECT_NEAR(wall.X_WG.translation().z(), 1.5, kTol);
  EXPECT_NEAR(wall.box_size_m.z(), 0.02, kTol);
  EXPECT_NEAR(wall.box_size_m.x() * wall.box_size_m.y(), 12.0, 1e-6);
  const Solid& pipe = solids[0];
  EXPECT_NEAR(pipe.length_m, 2.0, kTol);
  EXPECT_NEAR(std::abs(pipe.X_WG.linear().col(2).y()), 1.0, kTol);
}

TEST(Export, UrdfPassesCheckUrdf) {
  const auto dir = test_files::scratchDir("export", "urdf");
  const auto urdf = dir / "world.urdf";
  exportUrdf(pipeAndWall(), urdf);
  if (std::system("command -v check_urdf >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "check_urdf (liburdfdom-tools) not installed";
  }
  const std::string cmd = "check_urdf " + urdf.string() + " >/dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << toUrdf(pipeAndWall());
}

TEST(Export, SdfAndMjcfNameEverySolid) {
  const std::string sdf = toSdf(pipeAndWall());
  const std::string mjcf = toMjcf(pipeAndWall());
  for (const char* id : {"cyl-1", "pl-1"}) {
    EXPECT_NE(sdf.find(id), std::string::npos);
    EXPECT_NE(mjcf.find(id), std::string::npos);
  }
  EXPECT_EQ(sdf.find("cyl-2"), std::string::npos) << "rejected primitives are not exported";
  EXPECT_NE(mjcf.find("size=\"0.1 1\""), std::string::npos) << mjcf;  // radius, half-length
}

TEST(Export, MeshRoundTripsThroughAssimp) {
  const auto dir = test_files::scratchDir("export", "mesh");
  for (const char* name : {"world.obj", "world.stl", "world.ply", "world.glb"}) {
    SCOPED_TRACE(name);
    const auto path = dir / name;
    ExportParams params;
    params.cylinder_segments = 16;
    exportMesh(pipeAndWall(), path, params);
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(path.string(), aiProcess_JoinIdenticalVertices);
    ASSERT_NE(scene, nullptr) << importer.GetErrorString();
    unsigned faces = 0;
    for (unsigned i = 0; i < scene->mNumMeshes; ++i) faces += scene->mMeshes[i]->mNumFaces;
    EXPECT_EQ(faces, 12u + 4u * 16u);  // box: 12 triangles; cylinder: 4 per segment
  }
}

TEST(Export, UnknownMeshExtensionIsAnError) {
  EXPECT_THROW(exportMesh(pipeAndWall(), "/tmp/world.xyz"), Error);
  EXPECT_FALSE(std::filesystem::exists("/tmp/world.xyz"));
}

TEST(Tessellate, BoxVerticesLieOnTheBox) {
  Solid box;
  box.kind = Solid::Kind::kBox;
  box.box_size_m = {2, 4, 6};
  box.X_WG.translation() = Eigen::Vector3d(1, 1, 1);
  const TriangleSoup soup = tessellate({box}, 8);
  ASSERT_EQ(soup.vertices_W.size(), 8u);
  for (const auto& v : soup.vertices_W) {
    EXPECT_NEAR(std::abs(v.x() - 1), 1.0, 1e-12);
    EXPECT_NEAR(std::abs(v.z() - 1), 3.0, 1e-12);
  }
  // Outward orientation: every triangle's normal points away from the centre.
  for (const auto& t : soup.triangles) {
    const Eigen::Vector3d a = soup.vertices_W[t.x()], b = soup.vertices_W[t.y()],
                          c = soup.vertices_W[t.z()];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    EXPECT_GT(n.dot((a + b + c) / 3.0 - Eigen::Vector3d(1, 1, 1)), 0.0);
  }
}

}  // namespace
}  // namespace artisan::twin
