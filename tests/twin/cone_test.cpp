// Cones (reducers, issue 6) downstream of modeling: world.json, solids, FCL, Bullet, exports,
// evaluation against scenes::Cone.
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
#include "artisan/twin/solids.h"
#include "artisan/twin/world_model.h"

namespace artisan::twin {
namespace {

using modeling::ConePrimitive;

/// A reducer lying along y_W at (5, 0, 1): radius 0.15 at y = -0.2, 0.08 at y = +0.2.
WorldPrimitive reducer(const std::string& id = "cone-1",
                       const Eigen::Vector3d& direction = Eigen::Vector3d::UnitY()) {
  WorldPrimitive wp;
  wp.primitive.id = id;
  ConePrimitive c;
  c.axis_point_F = Eigen::Vector3d(5, 0, 1);
  c.axis_direction_F = direction;
  c.extent_min_m = -0.2;
  c.extent_max_m = 0.2;
  const bool flipped = direction.y() < 0;
  c.radius_min_end_m = flipped ? 0.08 : 0.15;
  c.radius_max_end_m = flipped ? 0.15 : 0.08;
  wp.primitive.shape = c;
  wp.primitive.fit_rms_m = 0.005;
  wp.primitive.point_count = 640;
  wp.primitive.sigma_radius_m = 0.001;
  wp.primitive.sigma_axis_rad = 0.005;
  wp.primitive.sigma_position_m = 0.002;
  return wp;
}

WorldModel reducerWorld() {
  WorldModel world;
  world.primitives.push_back(reducer());
  return world;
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

TEST(ConeWorld, RoundTripsThroughJson) {
  const WorldModel world = reducerWorld();
  const std::string text = worldToJsonString(world);
  EXPECT_NE(text.find("\"type\": \"cone\""), std::string::npos) << text;
  const WorldModel back = worldFromJsonString(text, "mem.json");
  ASSERT_EQ(back.primitives.size(), 1u);
  const auto& c = std::get<ConePrimitive>(back.primitives[0].primitive.shape);
  EXPECT_EQ(c.axis_point_F, Eigen::Vector3d(5, 0, 1));
  EXPECT_EQ(c.axis_direction_F, Eigen::Vector3d::UnitY());
  EXPECT_EQ(c.radius_min_end_m, 0.15);
  EXPECT_EQ(c.radius_max_end_m, 0.08);
  EXPECT_EQ(c.extent_min_m, -0.2);
  EXPECT_EQ(c.extent_max_m, 0.2);
  EXPECT_NEAR(back.primitives[0].primitive.sigma_axis_rad, 0.005, 1e-12);
  EXPECT_EQ(worldToJsonString(back), text);
}

TEST(ConeWorld, BadConesGiveOneLineErrorsNamingTheField) {
  const std::string axis =
      R"({"id": "c", "type": "cone", "axis": {"point": [5, 0, 1], "direction": [0, 1, 0]}, )";
  struct Case {
    std::string json, expect;
  };
  const Case cases[] = {
      {axis + R"("extent": [-0.2, 0.2], "radii": [-0.1, 0.08]})",
       "primitives[0].radii[0]: radius must be >= 0, got -0.1"},
      {axis + R"("extent": [-0.2, 0.2], "radii": [0.15, -2]})",
       "primitives[0].radii[1]: radius must be >= 0, got -2"},
      {axis + R"("extent": [-0.2, 0.2], "radii": [0, 0]})",
       "primitives[0].radii: the end radii must not both be 0"},
      {axis + R"("extent": [-0.2, 0.2], "radii": [0.1]})",
       "primitives[0].radii: expected [radius at t0, radius at t1]"},
      {axis + R"("extent": [-0.2, 0.2], "radii": [NaN, 0.1]})", "w.json"},
      {axis + R"("extent": [-0.2, 0.2], "radii": ["wide", 0.1]})",
       "primitives[0].radii[0]: expected a number"},
      {axis + R"("extent": [0.2, -0.2], "radii": [0.15, 0.08]})", "primitives[0].extent: t1 < t0"},
      {axis + R"("radii": [0.15, 0.08]})", "missing key 'extent'"},
      {axis + R"("extent": [-0.2, 0.2], "radius": 0.1})", "unknown key 'radius'"},
      {R"({"id": "c", "type": "cone", "axis": {"point": [5, 0, 1], "direction": [0, 2, 0]},
          "extent": [-0.2, 0.2], "radii": [0.15, 0.08]})",
       "primitives[0].axis.direction: expected a unit vector, got norm 2"},
  };
  for (const Case& c : cases) {
    const std::string error = errorOf(c.json);
    EXPECT_NE(error.find(c.expect), std::string::npos) << c.json << "\n -> " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    EXPECT_EQ(error.rfind("w.json", 0), 0u) << error;
  }
}

TEST(ConeSolids, AFrustumSolidIsScenesConeWithInflation) {
  SolidParams params;
  params.inflation_m = 0.01;
  const auto solids = worldSolids(reducerWorld(), params);
  ASSERT_EQ(solids.size(), 1u);
  const Solid& s = solids[0];
  EXPECT_EQ(s.kind, Solid::Kind::kFrustum);
  EXPECT_NEAR(s.radius_m, 0.16, 1e-12);
  EXPECT_NEAR(s.radius_top_m, 0.09, 1e-12);
  EXPECT_NEAR(s.length_m, 0.42, 1e-12);
  EXPECT_NEAR((s.X_WG.translation() - Eigen::Vector3d(5, 0, 1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.X_WG.linear().col(2) - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);
  // The circumscribed polytope's vertices lie outside both rims, the inscribed ones on them.
  for (const bool outer : {true, false}) {
    const auto v = frustumVertices_G(s, 16, outer);
    ASSERT_EQ(v.size(), 32u);
    const double scale = outer ? 1.0 / std::cos(std::numbers::pi / 16) : 1.0;
    EXPECT_NEAR(v[0].head<2>().norm(), scale * 0.16, 1e-12);
    EXPECT_NEAR(v[1].head<2>().norm(), scale * 0.09, 1e-12);
    EXPECT_NEAR(v[0].z(), -0.21, 1e-12);
  }
  WorldModel bad = reducerWorld();
  std::get<ConePrimitive>(bad.primitives[0].primitive.shape).radius_min_end_m = -0.1;
  try {
    worldSolids(bad);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cone cone-1 end radii must be >= 0"), std::string::npos)
        << e.what();
  }
}

TEST(ConeCollision, FclConvexFrustumDistanceMatchesClosedForm) {
  const CollisionWorld world = buildCollisionWorld(reducerWorld(), CollisionWorldParams{});
  ASSERT_EQ(world.size(), 1u);
  EXPECT_EQ(world.obstacles()[0].kind, ObstacleKind::kFrustum);
  // A vertical link above the middle of the axis (radius 0.115 there): the closest surface
  // point is on the slanted generator, |0.5 - 0.115| / sqrt(1 + 0.175^2) away from the link's
  // lower end. kPolytopeTol: a circumscribed 32-gon lies <= 0.5% of the radius outside.
  constexpr double kPolytopeTol = 1e-3;
  const Capsule above{{5, 0, 1.5}, {5, 0, 2.0}, 0.05};
  const auto d = world.minimumDistance({&above, 1});
  EXPECT_EQ(d.obstacle_id, "cone-1");
  EXPECT_NEAR(d.distance_m, 0.385 / std::sqrt(1 + 0.175 * 0.175) - 0.05, kPolytopeTol);
  // The taper is modelled: beside the thin end (r 0.08) a link 0.11 m from the axis is free,
  // beside the thick end (r 0.15) the same link collides.
  const Capsule thin{{5.11, 0.19, 0.5}, {5.11, 0.19, 1.5}, 0.01};
  const Capsule thick{{5.11, -0.19, 0.5}, {5.11, -0.19, 1.5}, 0.01};
  EXPECT_FALSE(world.collides({&thin, 1}));
  EXPECT_TRUE(world.collides({&thick, 1}));
}

TEST(ConePhysics, TheBulletHullKeepsTheTaper) {
  // Small balls dropped 0.11 m beside the axis: past the thin end (r ~0.082 there) the ball
  // falls by untouched; at the thick end (r ~0.148) it lands on the reducer and is deflected.
  PhysicsWorld physics = buildPhysicsWorld(reducerWorld());
  const auto results = physics.dropSpheres(
      {DropSphere{{5.11, 0.19, 2.0}, 0.01, 0.1}, DropSphere{{5.11, -0.19, 2.0}, 0.01, 0.1}});
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].outcome, DropResult::Outcome::kFellThrough);
  EXPECT_NEAR(results[0].p_W_final.x(), 5.11, 1e-6);
  EXPECT_NEAR(results[0].p_W_final.y(), 0.19, 1e-6);
  EXPECT_GT((results[1].p_W_final.head<2>() - Eigen::Vector2d(5.11, -0.19)).norm(), 0.01)
      << toString(results[1].outcome) << " on '" << results[1].support_id << "'";
}

TEST(ConeExport, UrdfSdfEncloseItMjcfAndMeshesKeepTheTaper) {
  const WorldModel world = reducerWorld();
  const std::string urdf = toUrdf(world);
  EXPECT_NE(urdf.find("<cylinder radius=\"0.15\" length=\"0.4\"/>"), std::string::npos) << urdf;
  const std::string sdf = toSdf(world);
  EXPECT_NE(sdf.find("<cylinder><radius>0.15</radius><length>0.4</length></cylinder>"),
            std::string::npos)
      << sdf;
  const std::string mjcf = toMjcf(world);
  EXPECT_NE(mjcf.find("<mesh name=\"cone-1_frustum\" vertex=\""), std::string::npos) << mjcf;
  EXPECT_NE(mjcf.find("type=\"mesh\" mesh=\"cone-1_frustum\""), std::string::npos) << mjcf;
  // The display mesh: rim vertices on the rims, closed and outward (signed volume just under
  // the frustum's pi L / 3 (r0^2 + r0 r1 + r1^2), the inscribed polygon's).
  const auto solids = worldSolids(world);
  const TriangleSoup soup = tessellate(solids, 48);
  const Eigen::Vector3d c(5, 0, 1);
  double volume = 0.0;
  for (const auto& t : soup.triangles) {
    const Eigen::Vector3d a = soup.vertices_W[t[0]] - c, b = soup.vertices_W[t[1]] - c,
                          d = soup.vertices_W[t[2]] - c;
    volume += a.dot(b.cross(d)) / 6.0;
  }
  const double exact = std::numbers::pi * 0.4 / 3.0 * (0.15 * 0.15 + 0.15 * 0.08 + 0.08 * 0.08);
  EXPECT_GT(volume, 0.99 * exact);
  EXPECT_LT(volume, exact);
  const auto path = test_files::scratchDir("cone", "mesh") / "world.stl";
  exportMesh(world, path);
  EXPECT_GT(std::filesystem::file_size(path), 1000u);
}

TEST(ConeEvaluation, EndRadiusErrorsAxisAndFalseCones) {
  scenes::Scene truth;
  scenes::Object r;
  r.name = "reducer";
  // z_O along -y_W: the bottom (z_O = -L/2) is at y = +0.2 (0.08), the top at y = -0.2 (0.15).
  r.shape = scenes::Cone{0.08, 0.15, 0.4};
  r.X_WO.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX())
                        .toRotationMatrix();  // z_O -> -y_W
  r.X_WO.translation() = Eigen::Vector3d(5, 0, 1);
  truth.objects.push_back(r);
  WorldModel world;
  WorldPrimitive rec = reducer();
  auto& c = std::get<ConePrimitive>(rec.primitive.shape);
  c.axis_point_F = Eigen::Vector3d(5.01, 0, 1);
  c.radius_min_end_m = 0.155;  // at y = -0.2
  c.radius_max_end_m = 0.078;  // at y = +0.2
  world.primitives.push_back(rec);
  WorldPrimitive far = reducer("cone-2");
  std::get<ConePrimitive>(far.primitive.shape).axis_point_F = Eigen::Vector3d(0, 3, 1);
  world.primitives.push_back(far);
  const EvaluationReport report = evaluateCylinders(world, truth);
  ASSERT_EQ(report.cones.size(), 1u);
  const ConeMatch& m = report.cones[0];
  EXPECT_EQ(m.primitive_id, "cone-1");
  EXPECT_NEAR(m.radius_bottom_error_m, 0.078 - 0.08, 1e-12);
  EXPECT_NEAR(m.radius_top_error_m, 0.155 - 0.15, 1e-12);
  EXPECT_NEAR(m.axis_offset_m, 0.01, 1e-12);
  EXPECT_NEAR(m.axis_angle_error_rad, 0.0, 1e-7);
  EXPECT_EQ(report.false_cones, std::vector<int>{1});
  EXPECT_EQ(report.true_cones_found, 1);
  EXPECT_TRUE(report.false_cylinders.empty());
}

}  // namespace
}  // namespace artisan::twin
