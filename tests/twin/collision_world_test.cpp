#include "artisan/twin/collision_world.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "artisan/common/error.h"

namespace artisan::twin {
namespace {

// FCL's GJK/EPA distance between curved convex shapes converges to about 1e-6 m; box and
// capsule pairs are closer. A looser bound would hide a wrong frame or size.
constexpr double kFclDistanceTol_m = 1e-4;
// Closed-form segment distance is exact up to rounding.
constexpr double kExactTol_m = 1e-12;

WorldPrimitive cylinderPrimitive(const std::string& id, const Eigen::Vector3d& point,
                                 const Eigen::Vector3d& direction, double radius_m, double t0,
                                 double t1, Status status = Status::kAccepted) {
  modeling::CylinderPrimitive cylinder;
  cylinder.axis_point_F = point;
  cylinder.axis_direction_F = direction.normalized();
  cylinder.radius_m = radius_m;
  cylinder.extent_min_m = t0;
  cylinder.extent_max_m = t1;
  WorldPrimitive entry;
  entry.primitive.id = id;
  entry.primitive.shape = cylinder;
  entry.status = status;
  return entry;
}

// The plane z = height (normal +z) bounded by a square of side `side_m` centred at the origin,
// rotated by `yaw_rad` about z.
WorldPrimitive floorPrimitive(const std::string& id, double height_m, double side_m,
                              double yaw_rad) {
  modeling::PlanePrimitive plane;
  plane.normal_F = Eigen::Vector3d::UnitZ();
  plane.offset_m = height_m;
  const Eigen::Rotation2Dd R(yaw_rad);
  for (const Eigen::Vector2d& corner : {Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1),
                                        Eigen::Vector2d(1, 1), Eigen::Vector2d(-1, 1)}) {
    const Eigen::Vector2d p = R * (0.5 * side_m * corner);
    plane.boundary_F.emplace_back(p.x(), p.y(), height_m);
  }
  WorldPrimitive entry;
  entry.primitive.id = id;
  entry.primitive.shape = plane;
  entry.status = Status::kAccepted;
  return entry;
}

Capsule capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) {
  return Capsule{a, b, r};
}

TEST(CollisionWorld, EmptyWorldHasNoContactAndInfiniteDistance) {
  const CollisionWorld world = buildCollisionWorld(WorldModel{}, CollisionWorldParams{});
  EXPECT_EQ(world.size(), 0u);
  const Capsule link = capsule({0, 0, 0}, {1, 0, 0}, 0.1);
  EXPECT_FALSE(world.collides({&link, 1}));
  EXPECT_TRUE(std::isinf(world.minimumDistance({&link, 1}).distance_m));
}

TEST(CollisionWorld, CylinderDistanceAndContactMatchClosedForm) {
  WorldModel model;
  // Vertical pipe: axis x = 1, y = 0, z in [0, 2], radius 0.1.
  model.primitives.push_back(cylinderPrimitive("cyl-1", {1, 0, 0}, {0, 0, 1}, 0.1, 0.0, 2.0));
  const CollisionWorld world = buildCollisionWorld(model, CollisionWorldParams{});
  ASSERT_EQ(world.size(), 1u);
  EXPECT_NEAR(world.obstacles()[0].X_WO(2, 3), 1.0, kExactTol_m) << "centre at mid extent";

  struct Case {
    const char* description;
    Capsule link;
    double expected_distance_m;  // 0 means contact
  };
  const Case cases[] = {
      {"horizontal link pointing at the pipe", capsule({0, 0, 1}, {0.5, 0, 1}, 0.1), 0.3},
      {"link parallel to the pipe", capsule({0.5, 0, 0.5}, {0.5, 0, 1.5}, 0.05), 0.35},
      {"link above the pipe's top end", capsule({1, 0, 2.5}, {1, 0, 3.0}, 0.1), 0.4},
      {"link through the pipe", capsule({0.5, 0, 1}, {1.5, 0, 1}, 0.02), 0.0},
      {"link touching within 1 mm", capsule({0, 0, 1}, {0.85, 0, 1}, 0.0505), 0.0},
  };
  for (const Case& c : cases) {
    const auto result = world.minimumDistance({&c.link, 1});
    if (c.expected_distance_m == 0.0) {
      EXPECT_TRUE(result.in_contact) << c.description;
      EXPECT_TRUE(world.collides({&c.link, 1})) << c.description;
      EXPECT_EQ(result.obstacle_id, "cyl-1") << c.description;
    } else {
      EXPECT_FALSE(world.collides({&c.link, 1})) << c.description;
      EXPECT_NEAR(result.distance_m, c.expected_distance_m, kFclDistanceTol_m) << c.description;
      EXPECT_EQ(result.obstacle_id, "cyl-1") << c.description;
    }
  }
}

TEST(CollisionWorld, FirstContactNamesCapsuleAndObstacle) {
  WorldModel model;
  model.primitives.push_back(cylinderPrimitive("pipe-a", {0, 0, 0}, {1, 0, 0}, 0.05, -1, 1));
  model.primitives.push_back(cylinderPrimitive("pipe-b", {0, 2, 0}, {1, 0, 0}, 0.05, -1, 1));
  const CollisionWorld world = buildCollisionWorld(model, CollisionWorldParams{});
  const std::vector<Capsule> links = {capsule({0, 1, -1}, {0, 1, 1}, 0.1),
                                      capsule({0, 2, -1}, {0, 2, 1}, 0.1)};
  const auto contact = world.firstContact(links);
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->capsule_index, 1u);
  EXPECT_EQ(contact->obstacle_id, "pipe-b");
  const auto distance = world.minimumDistance(std::span(links).first(1));
  EXPECT_NEAR(distance.distance_m, 1.0 - 0.05 - 0.1, kFclDistanceTol_m);
}

TEST(CollisionWorld, PlaneBecomesOrientedBoxBehindTheSurface) {
  WorldModel model;
  constexpr double kYaw_rad = std::numbers::pi / 6;
  model.primitives.push_back(floorPrimitive("pl-1", 0.0, 2.0, kYaw_rad));
  CollisionWorldParams params;
  params.plane_thickness_m = 0.05;
  const CollisionWorld world = buildCollisionWorld(model, params);
  ASSERT_EQ(world.size(), 1u);
  const ObstacleInfo& box = world.obstacles()[0];
  EXPECT_EQ(box.kind, ObstacleKind::kPlaneBox);
  // The minimum-area rectangle of a rotated square is that square.
  EXPECT_NEAR(box.size_m.x(), 2.0, 1e-9);
  EXPECT_NEAR(box.size_m.y(), 2.0, 1e-9);
  EXPECT_NEAR(box.size_m.z(), 0.05, 1e-12);
  EXPECT_NEAR(box.X_WO(2, 3), -0.025, 1e-12) << "box lies behind the surface";
  const double axis_angle_rad = std::atan2(box.X_WO(1, 0), box.X_WO(0, 0));
  EXPECT_NEAR(std::remainder(axis_angle_rad - kYaw_rad, std::numbers::pi / 2), 0.0, 1e-9);

  struct Case {
    const char* description;
    Capsule link;
    double expected_distance_m;
  };
  // A corner of the rotated square lies at radius sqrt(2) along yaw + 45 deg; a point at
  // radius 1.2 along yaw + 45 deg is inside the square, along yaw + 0 it is outside (side 1).
  const double c = std::cos(kYaw_rad), s = std::sin(kYaw_rad);
  const Case cases[] = {
      {"link above the floor", capsule({0, 0, 0.2}, {0.5, 0, 0.2}, 0.05), 0.15},
      {"link below the slab", capsule({0, 0, -0.2}, {0.5, 0, -0.2}, 0.05), 0.1},
      {"link inside the slab", capsule({0, 0, -0.03}, {0.3, 0, -0.03}, 0.001), 0.0},
      {"sphere beyond the square's side",
       capsule({1.2 * c, 1.2 * s, 0}, {1.2 * c, 1.2 * s, 0}, 0.1), 0.1},
  };
  for (const Case& cs : cases) {
    const auto result = world.minimumDistance({&cs.link, 1});
    if (cs.expected_distance_m == 0.0) {
      EXPECT_TRUE(result.in_contact) << cs.description;
    } else {
      EXPECT_FALSE(result.in_contact) << cs.description;
      EXPECT_NEAR(result.distance_m, cs.expected_distance_m, kFclDistanceTol_m) << cs.description;
    }
  }
}

TEST(CollisionWorld, StatusSelectionAndInflation) {
  WorldModel model;
  model.primitives.push_back(
      cylinderPrimitive("acc", {0, 0, 0}, {0, 0, 1}, 0.1, 0, 1, Status::kAccepted));
  model.primitives.push_back(
      cylinderPrimitive("cand", {5, 0, 0}, {0, 0, 1}, 0.1, 0, 1, Status::kCandidate));
  model.primitives.push_back(
      cylinderPrimitive("rej", {10, 0, 0}, {0, 0, 1}, 0.1, 0, 1, Status::kRejected));
  model.primitives[0].primitive.sigma_radius_m = 0.01;
  modeling::Primitive quadric;
  quadric.id = "quad-1";
  quadric.shape = modeling::QuadricPrimitive{};
  model.primitives.push_back({quadric, Status::kAccepted, {}});

  EXPECT_EQ(buildCollisionWorld(model, CollisionWorldParams{}).size(), 2u);
  CollisionWorldParams all;
  all.include_rejected = true;
  const CollisionWorld everything = buildCollisionWorld(model, all);
  EXPECT_EQ(everything.size(), 3u);
  EXPECT_EQ(everything.skippedQuadrics(), 1u);
  CollisionWorldParams accepted_only;
  accepted_only.include_candidates = false;
  EXPECT_EQ(buildCollisionWorld(model, accepted_only).size(), 1u);

  CollisionWorldParams inflated = accepted_only;
  inflated.safety_margin_m = 0.02;
  inflated.radius_sigma_factor = 3.0;
  const CollisionWorld world = buildCollisionWorld(model, inflated);
  EXPECT_NEAR(world.obstacles()[0].size_m.x(), 0.1 + 0.02 + 3 * 0.01, kExactTol_m);
  EXPECT_NEAR(world.obstacles()[0].size_m.z(), 1.0 + 2 * 0.02, kExactTol_m);
  const Capsule link = capsule({0.5, 0, 0.5}, {0.5, 0, 0.5}, 0.1);
  EXPECT_NEAR(world.minimumDistance({&link, 1}).distance_m, 0.5 - 0.15 - 0.1, kFclDistanceTol_m);
}

TEST(CollisionWorld, BadGeometryThrowsNamingThePrimitive) {
  struct Case {
    const char* description;
    WorldPrimitive entry;
    const char* message_part;
  };
  WorldPrimitive tilted = cylinderPrimitive("cyl-bad", {0, 0, 0}, {0, 0, 1}, 0.1, 0, 1);
  std::get<modeling::CylinderPrimitive>(tilted.primitive.shape).axis_direction_F = {0, 0, 2};
  WorldPrimitive thin = cylinderPrimitive("cyl-thin", {0, 0, 0}, {0, 0, 1}, -0.1, 0, 1);
  WorldPrimitive empty = cylinderPrimitive("cyl-empty", {0, 0, 0}, {0, 0, 1}, 0.1, 1, 1);
  WorldPrimitive nan = cylinderPrimitive("cyl-nan", {0, NAN, 0}, {0, 0, 1}, 0.1, 0, 1);
  WorldPrimitive open = floorPrimitive("pl-open", 0, 1, 0);
  std::get<modeling::PlanePrimitive>(open.primitive.shape).boundary_F.resize(2);
  WorldPrimitive line = floorPrimitive("pl-line", 0, 1, 0);
  std::get<modeling::PlanePrimitive>(line.primitive.shape).boundary_F = {
      {0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  const Case cases[] = {
      {"non-unit axis", tilted, "cyl-bad axis direction is not unit (norm 2)"},
      {"negative radius", thin, "cyl-thin radius must be > 0, got -0.1"},
      {"empty extent", empty, "cyl-empty has an empty extent [1, 1]"},
      {"NaN axis point", nan, "cyl-nan has a non-finite axis"},
      {"open boundary", open, "pl-open needs a boundary of >= 3 points to be bounded, got 2"},
      {"collinear boundary", line, "pl-line boundary is degenerate"},
  };
  for (const Case& c : cases) {
    WorldModel model;
    model.primitives.push_back(c.entry);
    try {
      buildCollisionWorld(model, CollisionWorldParams{});
      ADD_FAILURE() << c.description << ": no exception";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(c.message_part), std::string::npos)
          << c.description << ": " << e.what();
    }
  }
  CollisionWorldParams bad;
  bad.plane_thickness_m = 0.0;
  EXPECT_THROW(buildCollisionWorld(WorldModel{}, bad), Error);
}

TEST(CapsuleDistance, ClosedFormCases) {
  struct Case {
    const char* description;
    Capsule a, b;
    double expected_m;
  };
  const Case cases[] = {
      {"parallel offset", capsule({0, 0, 0}, {1, 0, 0}, 0.1), capsule({0, 1, 0}, {1, 1, 0}, 0.2),
       0.7},
      {"crossing skew lines", capsule({-1, 0, 0}, {1, 0, 0}, 0.1),
       capsule({0, -1, 0.5}, {0, 1, 0.5}, 0.1), 0.3},
      {"end to end collinear", capsule({0, 0, 0}, {1, 0, 0}, 0.1), capsule({2, 0, 0}, {3, 0, 0}, 0),
       0.9},
      {"two spheres", capsule({0, 0, 0}, {0, 0, 0}, 0.5), capsule({3, 4, 0}, {3, 4, 0}, 0.5), 4.0},
      {"overlap is negative", capsule({0, 0, 0}, {1, 0, 0}, 0.3),
       capsule({0.5, -1, 0.1}, {0.5, 1, 0.1}, 0.3), -0.5},
  };
  for (const Case& c : cases) {
    EXPECT_NEAR(capsuleDistance(c.a, c.b), c.expected_m, kExactTol_m) << c.description;
    EXPECT_NEAR(capsuleDistance(c.b, c.a), c.expected_m, kExactTol_m)
        << c.description << " (swapped)";
  }
}

TEST(CapsuleDistance, SphereAgainstCapsuleMatchesPointSegmentProjection) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-1.0, 1.0), radius(0.01, 0.1);
  for (int i = 0; i < 200; ++i) {
    const Capsule a{
        {coord(rng), coord(rng), coord(rng)}, {coord(rng), coord(rng), coord(rng)}, radius(rng)};
    const Capsule b{
        {coord(rng), coord(rng), coord(rng)}, {coord(rng), coord(rng), coord(rng)}, radius(rng)};
    // A zero-length capsule is a sphere: its distance to b is the point-segment distance by
    // projection, minus both radii.
    const Capsule sphere{a.p_A_W, a.p_A_W, a.radius_m};
    const Eigen::Vector3d d = b.p_B_W - b.p_A_W;
    const double t = std::clamp((sphere.p_A_W - b.p_A_W).dot(d) / d.squaredNorm(), 0.0, 1.0);
    const double expected = (sphere.p_A_W - (b.p_A_W + t * d)).norm() - a.radius_m - b.radius_m;
    EXPECT_NEAR(capsuleDistance(sphere, b), expected, kExactTol_m) << "pair " << i;
  }
}

}  // namespace
}  // namespace artisan::twin

namespace artisan::twin {
namespace {

TEST(CollisionWorld, UnexplainedScanPointsAreObstacles) {
  // An empty model, but the sensor saw a surface at (1, 0, 0): a capsule through it collides,
  // one 20 cm away is clear by 20 - 5 (sphere) - 2 (capsule radius) = 13 cm.
  const std::vector<Eigen::Vector3d> points = {{1.0, 0.0, 0.0}};
  const CollisionWorld world = buildCollisionWorld(WorldModel{}, {}, points, 0.05);
  ASSERT_EQ(world.size(), 1u);
  EXPECT_EQ(world.obstacles()[0].kind, ObstacleKind::kScanPoint);
  const std::vector<Capsule> through = {{{1.0, -1.0, 0.0}, {1.0, 1.0, 0.0}, 0.02}};
  const auto contact = world.firstContact(through);
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->obstacle_id, "scan-point");
  const std::vector<Capsule> beside = {{{1.2, -1.0, 0.0}, {1.2, 1.0, 0.0}, 0.02}};
  EXPECT_FALSE(world.collides(beside));
  constexpr double kDistanceTol_m = 1e-6;  // sphere-capsule distance is exact in FCL
  EXPECT_NEAR(world.minimumDistance(beside).distance_m, 0.13, kDistanceTol_m);
  EXPECT_THROW(buildCollisionWorld(WorldModel{}, {}, points, 0.0), Error);
}

}  // namespace
}  // namespace artisan::twin
