#include "artisan/twin/physics.h"

#include <gtest/gtest.h>

#include <string>

#include "artisan/common/error.h"

namespace artisan::twin {
namespace {

// Bullet resolves contacts with a penetration slop and position correction in single
// precision; a sphere resting on a static box or cylinder cap settles within a micrometre of the
// analytic height here. 1 mm leaves room for other step sizes and is still 20 times smaller than
// a wrong slab side (2 cm) or a missing margin.
constexpr double kRestHeightTol_m = 1e-3;
// A sphere dropped straight down on a level face must not wander sideways.
constexpr double kLateralTol_m = 1e-3;

// The plane z = height_m (normal +z, towards a sensor above) over a square of side side_m
// centred at (cx, cy): a reconstructed floor or grating.
WorldPrimitive levelPlane(const std::string& id, double height_m, double side_m, double cx = 0,
                          double cy = 0) {
  modeling::PlanePrimitive plane;
  plane.normal_F = Eigen::Vector3d::UnitZ();
  plane.offset_m = height_m;
  for (const auto& c : {Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1), Eigen::Vector2d(1, 1),
                        Eigen::Vector2d(-1, 1)}) {
    plane.boundary_F.emplace_back(cx + 0.5 * side_m * c.x(), cy + 0.5 * side_m * c.y(), height_m);
  }
  WorldPrimitive entry;
  entry.primitive.id = id;
  entry.primitive.shape = plane;
  entry.status = Status::kAccepted;
  return entry;
}

// A vertical cylinder (a tank) of radius_m standing on z = 0 up to z = height_m at (cx, cy).
WorldPrimitive verticalCylinder(const std::string& id, double radius_m, double height_m, double cx,
                                double cy) {
  modeling::CylinderPrimitive cylinder;
  cylinder.axis_point_F = {cx, cy, 0};
  cylinder.axis_direction_F = Eigen::Vector3d::UnitZ();
  cylinder.radius_m = radius_m;
  cylinder.extent_min_m = 0;
  cylinder.extent_max_m = height_m;
  WorldPrimitive entry;
  entry.primitive.id = id;
  entry.primitive.shape = cylinder;
  entry.status = Status::kAccepted;
  return entry;
}

WorldModel testWorld() {
  WorldModel world;
  world.primitives.push_back(levelPlane("grating", 1.0, 2.0));
  world.primitives.push_back(verticalCylinder("tank", 0.5, 1.5, 4.0, 0.0));
  return world;
}

TEST(PhysicsWorld, OneStaticBodyPerSolid) {
  const PhysicsWorld physics = buildPhysicsWorld(testWorld());
  ASSERT_EQ(physics.solids().size(), 2u);
  EXPECT_EQ(physics.solids()[0].id, "grating");
  EXPECT_EQ(physics.solids()[1].id, "tank");
}

TEST(PhysicsWorld, DroppedSpheresLandWhereTheAnalyticModelSays) {
  PhysicsWorld physics = buildPhysicsWorld(testWorld());
  constexpr double kRadius_m = 0.05;
  struct Case {
    std::string description;
    Eigen::Vector3d p_W_start;
    DropResult::Outcome outcome;
    std::string support_id;
    double rest_z_m;  // analytic centre height at rest (cases that come to rest)
  };
  const std::vector<Case> cases = {
      // The plane's visible face is z = 1; its slab lies below it.
      {"on the grating",
       {0.3, -0.2, 2.0},
       DropResult::Outcome::kAtRest,
       "grating",
       1.0 + kRadius_m},
      // The tank's top cap is the end of its fitted extent, z = 1.5.
      {"on the tank top", {4.1, 0.1, 2.5}, DropResult::Outcome::kAtRest, "tank", 1.5 + kRadius_m},
      {"where nothing is", {-3.0, 3.0, 2.0}, DropResult::Outcome::kFellThrough, "", 0.0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.description);
    DropParams params;
    params.floor_z_m = -1.0;
    const std::vector<DropResult> results =
        physics.dropSpheres({DropSphere{c.p_W_start, kRadius_m, 0.5}}, params);
    ASSERT_EQ(results.size(), 1u);
    const DropResult& r = results[0];
    EXPECT_EQ(toString(r.outcome), toString(c.outcome));
    EXPECT_EQ(r.support_id, c.support_id);
    if (c.outcome == DropResult::Outcome::kAtRest) {
      EXPECT_NEAR(r.p_W_final.z(), c.rest_z_m, kRestHeightTol_m);
      EXPECT_NEAR(r.p_W_final.x(), c.p_W_start.x(), kLateralTol_m);
      EXPECT_NEAR(r.p_W_final.y(), c.p_W_start.y(), kLateralTol_m);
      // Free fall from 1 m takes 0.45 s; settling plus the rest window adds well under 2 s.
      EXPECT_LT(r.time_s, 3.0);
    } else {
      EXPECT_LT(r.p_W_final.z(), params.floor_z_m);
    }
  }
}

TEST(PhysicsWorld, CandidatesCanBeLeftOut) {
  WorldModel world = testWorld();
  world.primitives[0].status = Status::kCandidate;
  PhysicsParams params;
  params.solids.include_candidates = false;
  PhysicsWorld physics = buildPhysicsWorld(world, params);
  ASSERT_EQ(physics.solids().size(), 1u);
  DropParams drop;
  drop.floor_z_m = 0.0;
  const auto results = physics.dropSpheres({DropSphere{{0, 0, 2}, 0.05, 1.0}}, drop);
  EXPECT_EQ(toString(results[0].outcome), "fell_through");
}

TEST(PhysicsWorld, DropsAreRepeatableAndLeaveTheWorldUnchanged) {
  PhysicsWorld physics = buildPhysicsWorld(testWorld());
  const std::vector<DropSphere> spheres = {DropSphere{{0.1, 0.1, 1.6}, 0.05, 1.0},
                                           DropSphere{{-0.4, 0.3, 1.3}, 0.08, 2.0}};
  const auto first = physics.dropSpheres(spheres);
  const auto second = physics.dropSpheres(spheres);
  ASSERT_EQ(first.size(), 2u);
  for (std::size_t i = 0; i < first.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(toString(first[i].outcome), "at_rest");
    EXPECT_EQ(first[i].p_W_final, second[i].p_W_final);  // deterministic: bit for bit
    EXPECT_EQ(first[i].time_s, second[i].time_s);
  }
  EXPECT_NEAR(first[1].p_W_final.z(), 1.0 + 0.08, kRestHeightTol_m);
}

TEST(PhysicsWorld, ASphereStillFallingAtTheTimeLimitIsReportedSo) {
  PhysicsWorld physics = buildPhysicsWorld(testWorld());
  DropParams params;
  params.max_time_s = 0.1;  // 5 cm of free fall: nowhere near the grating 9 m below
  const auto results = physics.dropSpheres({DropSphere{{0, 0, 10.0}, 0.05, 1.0}}, params);
  EXPECT_EQ(toString(results[0].outcome), "still_moving");
  EXPECT_NEAR(results[0].time_s, 0.1, 1.0 / 240.0);
  EXPECT_TRUE(results[0].support_id.empty());
}

TEST(PhysicsWorld, BadInputThrowsNamingTheValue) {
  PhysicsWorld physics = buildPhysicsWorld(testWorld());
  try {
    physics.dropSpheres({DropSphere{{0, 0, 2}, -0.1, 1.0}});
    FAIL() << "expected artisan::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("radius_m must be > 0, got -0.1"), std::string::npos)
        << e.what();
  }
  DropParams params;
  params.time_step_s = 0.0;
  EXPECT_THROW(physics.dropSpheres({}, params), Error);
  PhysicsParams bad;
  bad.restitution = 1.5;
  EXPECT_THROW(buildPhysicsWorld(testWorld(), bad), Error);
}

TEST(PhysicsWorld, EmptyWorldAndNoSpheres) {
  PhysicsWorld physics = buildPhysicsWorld(WorldModel{});
  EXPECT_TRUE(physics.solids().empty());
  EXPECT_TRUE(physics.dropSpheres({}).empty());
  DropParams params;
  params.floor_z_m = 0.0;
  const auto results = physics.dropSpheres({DropSphere{{0, 0, 1}, 0.05, 1.0}}, params);
  EXPECT_EQ(toString(results[0].outcome), "fell_through");
}

}  // namespace
}  // namespace artisan::twin
