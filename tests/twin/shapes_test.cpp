// Sphere and box primitives through the twin (issue 6): world.json, solids, FCL, Bullet,
// exports, meshes, renders and evaluation.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "../test_files.h"
#include "artisan/common/error.h"
#include "artisan/twin/collision_world.h"
#include "artisan/twin/evaluation.h"
#include "artisan/twin/export.h"
#include "artisan/twin/physics.h"
#include "artisan/twin/render.h"
#include "artisan/twin/solids.h"
#include "artisan/twin/world_model.h"

namespace artisan::twin {
namespace {

using modeling::BoxPrimitive;
using modeling::SpherePrimitive;

constexpr double kDeg = std::numbers::pi / 180.0;

WorldPrimitive sphere(const std::string& id, const Eigen::Vector3d& c, double r) {
  WorldPrimitive wp;
  wp.primitive.id = id;
  wp.primitive.shape = SpherePrimitive{c, r};
  wp.primitive.fit_rms_m = 0.004;
  wp.primitive.point_count = 420;
  wp.primitive.sigma_radius_m = 0.001;
  wp.primitive.sigma_position_m = 0.002;
  return wp;
}

WorldPrimitive box(const std::string& id, const Eigen::Vector3d& c, double yaw_rad,
                   const Eigen::Vector3d& size) {
  WorldPrimitive wp;
  wp.primitive.id = id;
  BoxPrimitive b;
  b.X_FB.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.X_FB.translation() = c;
  b.size_m = size;
  b.face_ids = {"pl-3", "pl-7"};
  b.face_regions = {3, 7};
  wp.primitive.shape = b;
  wp.primitive.point_count = 900;
  wp.primitive.region = 3;
  return wp;
}

WorldModel sampleWorld() {
  WorldModel world;
  world.primitives.push_back(sphere("sph-1", {5, 0.2, 1.0}, 0.25));
  world.primitives.push_back(box("box-1", {4, -1, 0.25}, 30 * kDeg, {0.6, 0.4, 0.5}));
  return world;
}

TEST(ShapesWorld, SphereAndBoxRoundTripThroughJson) {
  const WorldModel world = sampleWorld();
  const WorldModel back = worldFromJsonString(worldToJsonString(world), "mem.json");
  ASSERT_EQ(back.primitives.size(), 2u);
  const auto& s = std::get<SpherePrimitive>(back.primitives[0].primitive.shape);
  EXPECT_NEAR((s.center_F - Eigen::Vector3d(5, 0.2, 1.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.radius_m, 0.25, 1e-12);
  EXPECT_NEAR(back.primitives[0].primitive.sigma_radius_m, 0.001, 1e-12);
  EXPECT_NEAR(back.primitives[0].primitive.sigma_position_m, 0.002, 1e-12);
  const auto& b = std::get<BoxPrimitive>(back.primitives[1].primitive.shape);
  const auto& b0 = std::get<BoxPrimitive>(world.primitives[1].primitive.shape);
  EXPECT_NEAR((b.X_FB.matrix() - b0.X_FB.matrix()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((b.size_m - b0.size_m).norm(), 0.0, 1e-12);
  EXPECT_EQ(b.face_ids, b0.face_ids);
  EXPECT_EQ(b.face_regions, b0.face_regions);
  EXPECT_EQ(back.primitives[1].primitive.point_count, 900u);
  // And the text is stable through a second round.
  EXPECT_EQ(worldToJsonString(back), worldToJsonString(world));
}

std::string errorOf(const std::string& primitive_json) {
  const std::string text =
      R"({"format": "artisan-world", "version": 1, "primitives": [)" + primitive_json + "]}";
  try {
    worldFromJsonString(text, "w.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ShapesWorld, BadSpheresAndBoxesGiveOneLineErrorsNamingTheField) {
  const std::string sphere_ok = R"({"id": "s", "type": "sphere", "center": [1, 2, 3], )";
  struct Case {
    std::string json, expect;
  };
  const Case cases[] = {
      {sphere_ok + R"("radius": -0.1})", "primitives[0].radius: radius must be > 0, got -0.1"},
      {sphere_ok + R"("radius": 0})", "primitives[0].radius"},
      {R"({"id": "s", "type": "sphere", "center": [1, 2], "radius": 1})", "primitives[0].center"},
      {R"({"id": "s", "type": "sphere", "center": [1, 2, 3]})", "missing key 'radius'"},
      {sphere_ok + R"("radius": 1, "size": [1, 1, 1]})", "unknown key 'size'"},
      {sphere_ok + R"("radius": "big"})", "expected a number"},
      {R"({"id": "b", "type": "box", "center": [0, 0, 0], "orientation": [1, 0, 0, 0],
          "size": [0.6, 0, 0.5]})",
       "primitives[0].size[1]: box size must be > 0, got 0"},
      {R"({"id": "b", "type": "box", "center": [0, 0, 0], "orientation": [2, 0, 0, 0],
          "size": [0.6, 0.4, 0.5]})",
       "primitives[0].orientation: expected a unit quaternion, got norm 2"},
      {R"({"id": "b", "type": "box", "center": [0, 0, 0], "orientation": [1, 0, 0],
          "size": [0.6, 0.4, 0.5]})",
       "primitives[0].orientation: expected a quaternion [w, x, y, z]"},
      {R"({"id": "b", "type": "box", "center": [0, 0, 0], "orientation": [1, 0, 0, 0],
          "size": [0.6, 0.4, 0.5], "faces": [3]})",
       "primitives[0].faces[0]: expected a primitive id, got 3"},
      {R"({"id": "b", "type": "box", "center": [0, 0, 0], "orientation": [1, 0, 0, 0],
          "size": [0.6, 0.4, 0.5], "face_regions": [-7]})",
       "primitives[0].face_regions[0]: region label out of range"},
      {R"({"id": "b", "type": "box", "center": [0, 0, 0], "size": [0.6, 0.4, 0.5]})",
       "missing key 'orientation'"},
  };
  for (const Case& c : cases) {
    const std::string error = errorOf(c.json);
    EXPECT_NE(error.find(c.expect), std::string::npos) << c.json << "\n -> " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    EXPECT_EQ(error.rfind("w.json: ", 0), 0u) << error;
  }
}

TEST(ShapesSolids, SphereAndBoxBecomeSolidsWithInflation) {
  SolidParams params;
  params.inflation_m = 0.01;
  params.radius_sigma_factor = 2.0;
  const auto solids = worldSolids(sampleWorld(), params);
  ASSERT_EQ(solids.size(), 2u);
  EXPECT_EQ(solids[0].kind, Solid::Kind::kSphere);
  EXPECT_NEAR(solids[0].radius_m, 0.25 + 0.01 + 2 * 0.001, 1e-12);
  EXPECT_NEAR((solids[0].X_WG.translation() - Eigen::Vector3d(5, 0.2, 1.0)).norm(), 0, 1e-12);
  EXPECT_EQ(solids[1].kind, Solid::Kind::kBox);
  EXPECT_NEAR((solids[1].box_size_m - Eigen::Vector3d(0.62, 0.42, 0.52)).norm(), 0, 1e-12);
  // Geometry no solid can be made of is an error naming the primitive.
  WorldModel bad;
  bad.primitives.push_back(sphere("sph-9", {0, 0, 0}, -1));
  try {
    worldSolids(bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sph-9"), std::string::npos) << e.what();
  }
  WorldModel skew;
  skew.primitives.push_back(box("box-9", {0, 0, 0}, 0, {1, 1, 1}));
  std::get<BoxPrimitive>(skew.primitives[0].primitive.shape).X_FB.linear()(0, 0) = 2.0;
  EXPECT_THROW(worldSolids(skew), Error);
}

TEST(ShapesCollision, FclSphereAndBoxDistancesMatchClosedForm) {
  const CollisionWorld world = buildCollisionWorld(sampleWorld(), CollisionWorldParams{});
  ASSERT_EQ(world.size(), 2u);
  EXPECT_EQ(world.obstacles()[0].kind, ObstacleKind::kSphere);
  EXPECT_EQ(world.obstacles()[1].kind, ObstacleKind::kPlaneBox);
  // A vertical link 1 m beside the sphere's centre (and far from the box).
  const Capsule beside{{5, 1.2, 0.5}, {5, 1.2, 1.5}, 0.05};
  const auto d = world.minimumDistance({&beside, 1});
  EXPECT_EQ(d.obstacle_id, "sph-1");
  EXPECT_NEAR(d.distance_m, 1.0 - 0.25 - 0.05, 1e-4);
  const Capsule through{{5, 0.2, 0.5}, {5, 0.2, 1.5}, 0.02};
  EXPECT_TRUE(world.collides({&through, 1}));
  // Above the box's top (z = 0.5) by 0.3 m, at its centre.
  const Capsule above{{4, -1, 0.85}, {4, -1, 1.2}, 0.05};
  const auto da = world.minimumDistance({&above, 1});
  EXPECT_EQ(da.obstacle_id, "box-1");
  EXPECT_NEAR(da.distance_m, 0.3, 1e-4);
}

TEST(ShapesPhysics, ASphereDroppedOnTheBoxRestsOnItsTop) {
  PhysicsWorld physics = buildPhysicsWorld(sampleWorld());
  const auto results = physics.dropSpheres(
      {DropSphere{{4, -1, 1.5}, 0.05, 1.0}, DropSphere{{5, 0.2, 2.0}, 0.05, 1.0}});
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].support_id, "box-1");
  EXPECT_NEAR(results[0].p_W_final.z(), 0.5 + 0.05, 0.01);
  // Dropped on the top of the sphere's pole: touches it (it may roll off).
  EXPECT_TRUE(results[1].support_id == "sph-1" ||
              results[1].outcome != DropResult::Outcome::kAtRest)
      << toString(results[1].outcome) << " on '" << results[1].support_id << "'";
}

TEST(ShapesExport, NativeSphereAndBoxInUrdfSdfMjcf) {
  const WorldModel world = sampleWorld();
  const std::string urdf = toUrdf(world);
  EXPECT_NE(urdf.find("<sphere radius=\"0.25\"/>"), std::string::npos) << urdf;
  EXPECT_NE(urdf.find("<box size=\"0.6 0.4 0.5\"/>"), std::string::npos) << urdf;
  const std::string sdf = toSdf(world);
  EXPECT_NE(sdf.find("<sphere><radius>0.25</radius></sphere>"), std::string::npos) << sdf;
  EXPECT_NE(sdf.find("<box><size>0.6 0.4 0.5</size></box>"), std::string::npos) << sdf;
  const std::string mjcf = toMjcf(world);
  EXPECT_NE(mjcf.find("type=\"sphere\" size=\"0.25\""), std::string::npos) << mjcf;
  EXPECT_NE(mjcf.find("type=\"box\" size=\"0.3 0.2 0.25\""), std::string::npos) << mjcf;
}

TEST(ShapesExport, SphereMeshIsClosedAndOnTheSurface) {
  const auto solids = worldSolids(sampleWorld());
  const TriangleSoup soup = tessellate({solids[0]}, 24);
  ASSERT_FALSE(soup.triangles.empty());
  const Eigen::Vector3d c(5, 0.2, 1.0);
  for (const auto& v : soup.vertices_W) EXPECT_NEAR((v - c).norm(), 0.25, 1e-9);
  // Closed and outward: the signed volume (divergence theorem) is close to the sphere's.
  double volume = 0.0;
  for (const auto& t : soup.triangles) {
    const Eigen::Vector3d a = soup.vertices_W[t[0]] - c, b = soup.vertices_W[t[1]] - c,
                          d = soup.vertices_W[t[2]] - c;
    volume += a.dot(b.cross(d)) / 6.0;
  }
  const double exact = 4.0 / 3.0 * std::numbers::pi * std::pow(0.25, 3);
  EXPECT_GT(volume, 0.95 * exact);
  EXPECT_LT(volume, exact);
  const auto path = test_files::scratchDir("shapes", "mesh") / "world.obj";
  exportMesh(sampleWorld(), path);
  EXPECT_GT(std::filesystem::file_size(path), 1000u);
}

TEST(ShapesRender, SphereAndBoxAreDrawnInTheirColours) {
  WorldModel world = sampleWorld();
  ViewContent view;
  addWorld(view, world);
  RenderParams params;
  params.width_px = 160;
  params.height_px = 120;
  params.lighting = false;
  params.supersampling = 1;
  Camera camera;
  camera.p_W_eye = {5, 0.2, 6};  // above the sphere, looking down
  camera.p_W_target = {5, 0.2, 1};
  camera.up_W = Eigen::Vector3d::UnitX();
  camera.vertical_fov_rad = 20 * kDeg;
  params.camera = camera;
  const RgbImage image = render(view, params);
  const Eigen::Vector3d want = worldPrimitiveColor(world.primitives[0]);
  const auto at = image.at(80, 60);
  EXPECT_NEAR(at[0], want.x() * 255, 2);
  EXPECT_NEAR(at[1], want.y() * 255, 2);
  EXPECT_NEAR(at[2], want.z() * 255, 2);
  EXPECT_NE(worldPrimitiveColor(world.primitives[0]), worldPrimitiveColor(world.primitives[1]));
}

TEST(ShapesEvaluation, SpheresAndBoxesMatchTheTruthAndFalseOnesAreCounted) {
  scenes::Scene truth;
  scenes::Object ball;
  ball.name = "ball";
  ball.shape = scenes::Sphere{0.25};
  ball.X_WO.translation() = Eigen::Vector3d(5, 0.2, 1.0);
  truth.objects.push_back(ball);
  scenes::Object cabinet;
  cabinet.name = "control-box";
  cabinet.shape = scenes::Box{Eigen::Vector3d(0.3, 0.2, 0.25)};
  cabinet.X_WO.linear() = Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  cabinet.X_WO.translation() = Eigen::Vector3d(4, -1, 0.25);
  truth.objects.push_back(cabinet);
  WorldModel world;
  world.primitives.push_back(sphere("sph-1", {5.01, 0.2, 1.0}, 0.24));
  // The same box with its axes permuted (x_B along the true y_O): sizes follow the axes.
  WorldPrimitive b = box("box-1", {4, -1.02, 0.25}, 120 * kDeg, {0.41, 0.61, 0.5});
  world.primitives.push_back(b);
  world.primitives.push_back(sphere("sph-2", {0, 3, 1}, 0.1));  // nothing there
  const EvaluationReport report = evaluateCylinders(world, truth);
  ASSERT_EQ(report.spheres.size(), 1u);
  EXPECT_EQ(report.spheres[0].primitive_id, "sph-1");
  EXPECT_NEAR(report.spheres[0].size_error_m.x(), -0.01, 1e-12);
  EXPECT_NEAR(report.spheres[0].center_offset_m, 0.01, 1e-12);
  ASSERT_EQ(report.boxes.size(), 1u);
  EXPECT_EQ(report.boxes[0].primitive_id, "box-1");
  EXPECT_NEAR(report.boxes[0].size_error_m.x(), 0.01, 1e-9);
  EXPECT_NEAR(report.boxes[0].size_error_m.y(), 0.01, 1e-9);
  EXPECT_NEAR(report.boxes[0].size_error_m.z(), 0.0, 1e-9);
  EXPECT_NEAR(report.boxes[0].center_offset_m, 0.02, 1e-12);
  EXPECT_EQ(report.false_spheres, std::vector<int>{2});
  EXPECT_TRUE(report.false_boxes.empty());
  EXPECT_EQ(report.true_spheres_found, 1);
  EXPECT_EQ(report.true_boxes_found, 1);
  EXPECT_TRUE(report.false_cylinders.empty());
}

}  // namespace
}  // namespace artisan::twin
