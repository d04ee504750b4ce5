// Torus segments (pipe elbows, issue 6) through the twin: world.json, solids, FCL, Bullet,
// exports, meshes, renders and evaluation; and modeling's ray-torus intersection against the
// exact quartic of scenes/ (modeling's own tests cannot link scenes/).
#include "artisan/modeling/torus.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>

#include "../test_files.h"
#include "artisan/common/error.h"
#include "artisan/scenes/geometry.h"
#include "artisan/twin/collision_world.h"
#include "artisan/twin/evaluation.h"
#include "artisan/twin/export.h"
#include "artisan/twin/physics.h"
#include "artisan/twin/render.h"
#include "artisan/twin/solids.h"
#include "artisan/twin/world_model.h"

namespace artisan::twin {
namespace {

using modeling::TorusSegmentPrimitive;
constexpr double kPi = std::numbers::pi;

// A horizontal 90 degree elbow (bend plane z = 1) centred at (5, 0, 1): R 0.25, r 0.1.
WorldPrimitive torus(const std::string& id) {
  WorldPrimitive wp;
  wp.primitive.id = id;
  TorusSegmentPrimitive t;
  t.X_FT.translation() = Eigen::Vector3d(5, 0, 1);
  t.major_radius_m = 0.25;
  t.minor_radius_m = 0.1;
  t.sweep_rad = kPi / 2;
  t.joins = {"cyl-1", "cyl-2"};
  wp.primitive.shape = t;
  wp.primitive.fit_rms_m = 0.005;
  wp.primitive.point_count = 144;
  wp.primitive.sigma_radius_m = 0.001;
  wp.primitive.sigma_position_m = 0.003;
  return wp;
}

WorldModel sampleWorld() {
  WorldModel world;
  world.primitives.push_back(torus("tor-1"));
  return world;
}

TEST(TorusWorld, RoundTripThroughJsonWithItsJoins) {
  const WorldModel world = sampleWorld();
  const std::string text = worldToJsonString(world);
  EXPECT_NE(text.find("\"torus_segment\""), std::string::npos) << text;
  const WorldModel back = worldFromJsonString(text, "mem.json");
  ASSERT_EQ(back.primitives.size(), 1u);
  const auto& t = std::get<TorusSegmentPrimitive>(back.primitives[0].primitive.shape);
  const auto& t0 = std::get<TorusSegmentPrimitive>(world.primitives[0].primitive.shape);
  EXPECT_NEAR((t.X_FT.matrix() - t0.X_FT.matrix()).norm(), 0.0, 1e-12);
  EXPECT_EQ(t.major_radius_m, t0.major_radius_m);
  EXPECT_EQ(t.minor_radius_m, t0.minor_radius_m);
  EXPECT_EQ(t.sweep_rad, t0.sweep_rad);
  EXPECT_EQ(t.joins, t0.joins);
  EXPECT_EQ(worldToJsonString(back), text);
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

TEST(TorusWorld, BadTorusSegmentsGiveOneLineErrorsNamingTheField) {
  const std::string head =
      R"({"id": "t", "type": "torus_segment", "center": [1, 2, 3], "orientation": [1, 0, 0, 0], )";
  struct Case {
    std::string json, expect;
  };
  const Case cases[] = {
      {head + R"("major_radius": 0.25, "minor_radius": -0.1, "sweep": 1.5})",
       "primitives[0].minor_radius: minor_radius must be > 0, got -0.1"},
      {head + R"("major_radius": 0, "minor_radius": 0.1, "sweep": 1.5})",
       "primitives[0].major_radius: major_radius must be > 0, got 0"},
      // JSON has no NaN: null stands for it, and an overflow is the parser's error.
      {head + R"("major_radius": 0.25, "minor_radius": 0.1, "sweep": null})",
       "primitives[0].sweep: expected a number, got null"},
      {head + R"("major_radius": 0.25, "minor_radius": 0.1, "sweep": 1e999})",
       "number overflow parsing '1e999'"},
      {head + R"("major_radius": 0.25, "minor_radius": 0.1, "sweep": 7})",
       "primitives[0].sweep: sweep must be <= 2 pi, got 7"},
      {head + R"("major_radius": 0.1, "minor_radius": 0.25, "sweep": 1.5})",
       "primitives[0].minor_radius: minor_radius must be < major_radius"},
      {head + R"("major_radius": 0.25, "minor_radius": 0.1})", "missing key 'sweep'"},
      {head + R"("major_radius": 0.25, "minor_radius": 0.1, "sweep": 1.5, "joins": [3]})",
       "primitives[0].joins[0]: expected a primitive id, got 3"},
      {head + R"("major_radius": 0.25, "minor_radius": 0.1, "sweep": 1.5, "radius": 1})",
       "unknown key 'radius'"},
      {R"({"id": "t", "type": "torus_segment", "center": [1, 2, 3], "orientation": [2, 0, 0, 0],
          "major_radius": 0.25, "minor_radius": 0.1, "sweep": 1.5})",
       "primitives[0].orientation: expected a unit quaternion, got norm 2"},
  };
  for (const Case& c : cases) {
    const std::string error = errorOf(c.json);
    EXPECT_NE(error.find(c.expect), std::string::npos) << c.json << "\n -> " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    EXPECT_EQ(error.rfind("w.json: ", 0), 0u) << error;
  }
}

TEST(TorusSolids, TorusBecomesASolidWithInflation) {
  SolidParams params;
  params.inflation_m = 0.01;
  params.radius_sigma_factor = 2.0;
  const auto solids = worldSolids(sampleWorld(), params);
  ASSERT_EQ(solids.size(), 1u);
  EXPECT_EQ(solids[0].kind, Solid::Kind::kTorus);
  EXPECT_NEAR(solids[0].radius_m, 0.1 + 0.01 + 2 * 0.001, 1e-12);
  EXPECT_EQ(solids[0].major_radius_m, 0.25);
  EXPECT_EQ(solids[0].sweep_rad, kPi / 2);
  WorldModel bad = sampleWorld();
  std::get<TorusSegmentPrimitive>(bad.primitives[0].primitive.shape).minor_radius_m = 0.3;
  try {
    worldSolids(bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("tor-1"), std::string::npos) << e.what();
  }
}

TEST(TorusExport, MeshIsClosedOnTheSurfaceWithPappusVolume) {
  const auto solids = worldSolids(sampleWorld());
  const TriangleSoup soup = tessellate(solids, 32);
  ASSERT_FALSE(soup.triangles.empty());
  const Eigen::Isometry3d X_WT =
      std::get<TorusSegmentPrimitive>(sampleWorld().primitives[0].primitive.shape).X_FT;
  const Eigen::Vector3d c = X_WT.translation();
  double volume = 0.0;
  for (const auto& t : soup.triangles) {
    const Eigen::Vector3d a = soup.vertices_W[t[0]] - c, b = soup.vertices_W[t[1]] - c,
                          d = soup.vertices_W[t[2]] - c;
    volume += a.dot(b.cross(d)) / 6.0;
  }
  // Pappus: pi r^2 (tube section) times R sweep (the centre line's length).
  const double exact = kPi * 0.1 * 0.1 * 0.25 * kPi / 2;
  EXPECT_GT(volume, 0.97 * exact);  // the inscribed 32-gon holds 99.4% of the section
  EXPECT_LT(volume, 1.001 * exact);
}

TEST(TorusExport, UrdfSdfMjcfReferToTheElbowMeshWrittenBesideTheFile) {
  const WorldModel world = sampleWorld();
  EXPECT_NE(toUrdf(world).find("<mesh filename=\"artisan_world.tor-1.stl\"/>"), std::string::npos)
      << toUrdf(world);
  EXPECT_NE(toSdf(world).find("<mesh><uri>artisan_world.tor-1.stl</uri></mesh>"),
            std::string::npos);
  const std::string mjcf = toMjcf(world);
  EXPECT_NE(mjcf.find("<mesh name=\"tor-1\" file=\"artisan_world.tor-1.stl\"/>"), std::string::npos)
      << mjcf;
  EXPECT_NE(mjcf.find("type=\"mesh\" mesh=\"tor-1\""), std::string::npos) << mjcf;
  const auto dir = test_files::scratchDir("torus", "export");
  exportUrdf(world, dir / "cell.urdf");
  std::ifstream in(dir / "cell.urdf");
  const std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(urdf.find("<mesh filename=\"cell.tor-1.stl\"/>"), std::string::npos) << urdf;
  ASSERT_TRUE(std::filesystem::exists(dir / "cell.tor-1.stl"));
  EXPECT_GT(std::filesystem::file_size(dir / "cell.tor-1.stl"), 1000u);
  exportMesh(world, dir / "cell.obj");
  EXPECT_GT(std::filesystem::file_size(dir / "cell.obj"), 1000u);
  std::filesystem::remove_all(dir);
}

TEST(TorusCollision, FclDistanceToTheElbowMatchesClosedForm) {
  const CollisionWorld world = buildCollisionWorld(sampleWorld(), CollisionWorldParams{});
  ASSERT_EQ(world.size(), 1u);
  EXPECT_EQ(world.obstacles()[0].kind, ObstacleKind::kTorus);
  // The arc's middle at 45 degrees: centre line at (5 + R cos, R sin, 1).
  const Eigen::Vector3d mid(5 + 0.25 * std::cos(kPi / 4), 0.25 * std::sin(kPi / 4), 1.0);
  const Capsule through{mid - Eigen::Vector3d(0, 0, 0.5), mid + Eigen::Vector3d(0, 0, 0.5), 0.02};
  EXPECT_TRUE(world.collides({&through, 1}));
  // A vertical link 0.5 m outside the tube, radially from the bend centre.
  const Eigen::Vector3d out_dir(std::cos(kPi / 4), std::sin(kPi / 4), 0);
  const Eigen::Vector3d p = Eigen::Vector3d(5, 0, 1) + (0.25 + 0.1 + 0.5 + 0.05) * out_dir;
  const Capsule beside{p - Eigen::Vector3d(0, 0, 0.3), p + Eigen::Vector3d(0, 0, 0.3), 0.05};
  const auto d = world.minimumDistance({&beside, 1});
  EXPECT_EQ(d.obstacle_id, "tor-1");
  // The tessellation is inscribed: at most r (1 - cos(pi / 32)) + R (1 - cos(pi / 2m)) = 1 mm
  // further away than the true surface.
  EXPECT_NEAR(d.distance_m, 0.5, 0.0015);
  // Through the hole of the bend (its centre, 0.25 from the centre line): free.
  const Capsule hole{{5, 0, 0.5}, {5, 0, 1.5}, 0.1};
  EXPECT_FALSE(world.collides({&hole, 1}));
}

TEST(TorusPhysics, ASphereDroppedOnTheElbowRestsOnItsTop) {
  PhysicsWorld physics = buildPhysicsWorld(sampleWorld());
  const Eigen::Vector3d top(5 + 0.25 * std::cos(kPi / 4), 0.25 * std::sin(kPi / 4), 2.0);
  const auto results = physics.dropSpheres({DropSphere{top, 0.03, 1.0}});
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].support_id, "tor-1");
  // On the tube's top (z = 1 + r), or rolled off its curved top: then still touching it.
  EXPECT_GT(results[0].p_W_final.z(), 1.0);
}

TEST(TorusRender, TheElbowIsDrawnInItsColour) {
  WorldModel world = sampleWorld();
  ViewContent view;
  addWorld(view, world);
  RenderParams params;
  params.width_px = 160;
  params.height_px = 120;
  params.lighting = false;
  params.supersampling = 1;
  Camera camera;
  const Eigen::Vector3d mid(5 + 0.25 * std::cos(kPi / 4), 0.25 * std::sin(kPi / 4), 1.0);
  camera.p_W_eye = mid + Eigen::Vector3d(0, 0, 5);  // above the arc's middle, looking down
  camera.p_W_target = mid;
  camera.up_W = Eigen::Vector3d::UnitX();
  camera.vertical_fov_rad = 10 * kPi / 180;
  params.camera = camera;
  const RgbImage image = render(view, params);
  const Eigen::Vector3d want = worldPrimitiveColor(world.primitives[0]);
  const auto at = image.at(80, 60);
  EXPECT_NEAR(at[0], want.x() * 255, 2);
  EXPECT_NEAR(at[1], want.y() * 255, 2);
  EXPECT_NEAR(at[2], want.z() * 255, 2);
}

TEST(TorusEvaluation, ElbowsMatchTheTruthAndFalseOnesAreCounted) {
  scenes::Scene truth;
  scenes::Object bend;
  bend.name = "elbow";
  bend.shape = scenes::TorusSegment{0.25, 0.1, kPi / 2};
  bend.X_WO.translation() = Eigen::Vector3d(5, 0, 1);
  truth.objects.push_back(bend);
  WorldModel world;
  WorldPrimitive found = torus("tor-1");
  auto& t = std::get<TorusSegmentPrimitive>(found.primitive.shape);
  t.minor_radius_m = 0.098;
  t.major_radius_m = 0.26;
  t.X_FT.translation() = Eigen::Vector3d(5.01, 0, 1);
  world.primitives.push_back(found);
  WorldPrimitive far = torus("tor-2");
  std::get<TorusSegmentPrimitive>(far.primitive.shape).X_FT.translation() =
      Eigen::Vector3d(0, 3, 1);
  world.primitives.push_back(far);
  const EvaluationReport report = evaluateCylinders(world, truth);
  ASSERT_EQ(report.tori.size(), 1u);
  EXPECT_EQ(report.tori[0].primitive_id, "tor-1");
  EXPECT_NEAR(report.tori[0].minor_radius_error_m, -0.002, 1e-12);
  EXPECT_NEAR(report.tori[0].major_radius_error_m, 0.01, 1e-12);
  EXPECT_NEAR(report.tori[0].center_offset_m, 0.01, 1e-12);
  EXPECT_EQ(report.false_tori, std::vector<int>{1});
  EXPECT_EQ(report.true_tori_found, 1);
  EXPECT_TRUE(report.false_cylinders.empty());
}

// modeling::torusHitRange against scenes' exact quartic on 20000 random rays at a random
// elbow: the same first hit within 1e-7 m wherever both see one; they may disagree on
// hit/miss only for rays grazing the tube within 1e-6 m (either tangent solution is right).
TEST(TorusIntersection, ModelingAgreesWithScenesExactQuartic) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const scenes::TorusSegment shape{0.25, 0.1, kPi / 2};
  TorusSegmentPrimitive t;
  t.major_radius_m = shape.major_radius_m;
  t.minor_radius_m = shape.minor_radius_m;
  t.sweep_rad = shape.sweep_rad;
  int hits = 0, disagreements = 0;
  for (int k = 0; k < 20000; ++k) {
    // Origins 3-8 m away, aimed at random points of the elbow's bounding box.
    const Eigen::Vector3d target(0.4 * U(rng), 0.4 * U(rng), 0.12 * U(rng));
    const Eigen::Vector3d origin =
        Eigen::Vector3d(U(rng), U(rng), U(rng)).normalized() * (5.5 + 2.5 * U(rng));
    const Eigen::Vector3d u = (target - origin).normalized();
    const auto exact = scenes::intersectShape(scenes::Shape{shape}, {origin, u}, 0.0, 100.0);
    const modeling::TorusHit mine = modeling::torusHitRange(origin, u, t);
    const bool mine_hit = mine.hit && mine.in_sweep;
    if (exact && mine_hit) {
      ++hits;
      EXPECT_NEAR(mine.range_m, exact->t, 1e-7) << k;
    } else if (exact.has_value() != mine_hit) {
      // Only a graze (or an end's rim) may differ: the ray passes within 1e-6 m of the tube.
      const Eigen::Vector3d p = origin + (exact ? exact->t : mine.range_m) * u;
      const double graze = std::abs(modeling::torusSignedDistance(t, p));
      if (graze > 1e-6) ++disagreements;
    }
  }
  EXPECT_GT(hits, 3000);
  EXPECT_EQ(disagreements, 0);
}

}  // namespace
}  // namespace artisan::twin
