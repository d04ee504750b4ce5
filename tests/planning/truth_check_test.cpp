#include "artisan/planning/truth_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "artisan/common/error.h"
#include "artisan/scenes/geometry.h"

namespace artisan::planning {
namespace {

// The branch-and-bound accuracy asked for in these tests; the result may exceed the true
// minimum by at most this, never fall below it (beyond rounding).
constexpr double kTol_m = 1e-3;
constexpr double kRounding_m = 1e-12;

std::string robotFile(const std::string& name) {
  return std::string(ARTISAN_SOURCE_DIR) + "/robots/" + name;
}

scenes::Object sphereAt(const std::string& name, const Eigen::Vector3d& p_W, double radius_m) {
  scenes::Object object;
  object.name = name;
  object.X_WO = Eigen::Translation3d(p_W);
  object.shape = scenes::Sphere{radius_m};
  return object;
}

// A capped vertical cylinder (a pipe standing on the floor).
scenes::Object pipeAt(const std::string& name, const Eigen::Vector3d& p_W, double radius_m) {
  scenes::Object object;
  object.name = name;
  object.role = scenes::Role::kPipe;
  object.X_WO = Eigen::Translation3d(p_W);
  object.shape = scenes::Cylinder{radius_m, 2.0, true};
  return object;
}

TEST(CapsuleClearance, MatchesClosedFormDistances) {
  scenes::Scene scene;
  scene.objects.push_back(sphereAt("ball", {0, 0, 0}, 0.2));
  scenes::Object box;
  box.name = "crate";
  box.X_WO = Eigen::Translation3d(5, 0, 0);
  box.shape = scenes::Box{{0.5, 0.5, 0.5}};
  scene.objects.push_back(box);
  struct Case {
    const char* description;
    twin::Capsule capsule;
    double expected_m;
    const char* object;
  };
  const Case cases[] = {
      {"segment passing the ball", {{1, -1, 0}, {1, 1, 0}, 0.1}, 1.0 - 0.2 - 0.1, "ball"},
      {"segment ending near the ball", {{0.5, 0, 0}, {2, 0, 0}, 0.05}, 0.5 - 0.2 - 0.05, "ball"},
      {"sphere link", {{0, 0.7, 0}, {0, 0.7, 0}, 0.1}, 0.7 - 0.2 - 0.1, "ball"},
      {"segment parallel to a box face",
       {{4.0, -0.5, 0.8}, {6.0, -0.5, 0.8}, 0.1},
       0.3 - 0.1,
       "crate"},
      {"segment through the ball", {{-1, 0, 0}, {1, 0, 0}, 0.05}, -0.2 - 0.05, "ball"},
  };
  for (const Case& c : cases) {
    const CapsuleClearance result = capsuleClearance(scene, c.capsule, kTol_m);
    EXPECT_GE(result.clearance_m, c.expected_m - kRounding_m) << c.description;
    EXPECT_LE(result.clearance_m, c.expected_m + kTol_m) << c.description;
    EXPECT_EQ(scene.objects[static_cast<std::size_t>(result.object_index)].name, c.object)
        << c.description;
  }
  EXPECT_TRUE(std::isinf(capsuleClearance(scenes::Scene{}, cases[0].capsule, kTol_m).clearance_m));
}

TEST(CapsuleClearance, AgreesWithDenseSamplingOnRandomScenes) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> coord(-1.0, 1.0), radius(0.05, 0.3);
  for (int trial = 0; trial < 30; ++trial) {
    scenes::Scene scene;
    for (int i = 0; i < 4; ++i)
      scene.objects.push_back(sphereAt(
          std::string("s").append(std::to_string(i)),
          {coord(rng) * 2, coord(rng) * 2, coord(rng) * 2}, radius(rng)));
    const twin::Capsule capsule{
        {coord(rng), coord(rng), coord(rng)}, {coord(rng), coord(rng), coord(rng)}, 0.05};
    // Dense sampling gives an upper bound of the minimum, and is within L * h / 2 above it.
    constexpr int kSamples = 20000;
    double dense = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= kSamples; ++k) {
      const double t = static_cast<double>(k) / kSamples;
      dense = std::min(
          dense, scenes::signedDistance(scene, capsule.p_A_W + t * (capsule.p_B_W - capsule.p_A_W))
                         .distance_m -
                     capsule.radius_m);
    }
    const double sampling_gap_m = 0.5 * (capsule.p_B_W - capsule.p_A_W).norm() / kSamples;
    const CapsuleClearance result = capsuleClearance(scene, capsule, kTol_m);
    EXPECT_GE(result.clearance_m, dense - sampling_gap_m - kRounding_m) << "trial " << trial;
    EXPECT_LE(result.clearance_m, dense + kTol_m) << "trial " << trial;
  }
}

Path planarPath(const std::vector<Eigen::Vector3d>& waypoints) {
  Path path;
  path.robot = "planar3";
  path.joint_names = {"joint_1", "joint_2", "joint_3"};
  for (const auto& q : waypoints) path.waypoints.push_back(q);
  return path;
}

TEST(TruthCheck, FreeSweepHasTheAnalyticClearance) {
  const RobotModel arm = loadRobot(robotFile("planar3.urdf"));
  // The stretched arm (tip capsule ends 1.2 m out, radius 0.05) sweeps from -1 to +1 rad past
  // a ball at 1.5 m on +x: the closest approach is at q1 = 0, 1.5 - 1.2 - 0.1 - 0.05 m.
  scenes::Scene scene;
  scene.objects.push_back(sphereAt("ball", {1.5, 0, 0}, 0.1));
  const Path path = planarPath({Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(1, 0, 0)});
  const TruthCheckResult result = checkPathAgainstTruth(arm, scene, path, TruthCheckParams{});
  EXPECT_TRUE(result.collision_free());
  EXPECT_EQ(result.colliding_states, 0u);
  EXPECT_GE(result.min_clearance_m, 0.15 - kRounding_m);
  EXPECT_LE(result.min_clearance_m, 0.15 + kTol_m);
  EXPECT_EQ(result.link, "link_3");
  EXPECT_EQ(result.object, "ball");
  EXPECT_EQ(result.waypoint_index, 0u);
  EXPECT_NEAR(result.segment_fraction, 0.5, 1e-12);
  EXPECT_NEAR(result.q_at_min[0], 0.0, 1e-12);
  // Step count: the joint_1 lever arm is 1.25 m, 2 rad -> 2.5 m of tip travel at <= 1 cm.
  EXPECT_EQ(result.states_checked, 251u);
  EXPECT_LE(result.max_step_displacement_m, 0.01 + 1e-15);
  EXPECT_LT(result.continuous_lower_bound_m, result.min_clearance_m);
  EXPECT_GT(result.continuous_lower_bound_m, 0.15 - kTol_m - 0.005 - kRounding_m);
  ASSERT_EQ(result.per_link.size(), 3u) << "base_link and tool have no geometry";
  EXPECT_EQ(result.per_link[0].link, "link_1");
  EXPECT_NEAR(result.per_link[0].min_clearance_m, 1.5 - 0.5 - 0.1 - 0.05, kTol_m);
}

TEST(TruthCheck, BasePoseOfThePathIsUsed) {
  const RobotModel arm = loadRobot(robotFile("planar3.urdf"));
  scenes::Scene scene;
  scene.objects.push_back(sphereAt("ball", {1.5 + 10, 0, 2}, 0.1));
  Path path = planarPath({Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(1, 0, 0)});
  path.X_WB = basePoseFromXyzYaw(10, 0, 2, 0);
  const TruthCheckResult result = checkPathAgainstTruth(arm, scene, path, TruthCheckParams{});
  EXPECT_NEAR(result.min_clearance_m, 0.15, kTol_m);
}

TEST(TruthCheck, PathThroughAPipeIsFlagged) {
  const RobotModel arm = loadRobot(robotFile("planar3.urdf"));
  // A pipe standing at x = 0.8: the stretched arm sweeping through q1 = 0 hits it with
  // link_2 (x from 0.5 to 0.9), once.
  scenes::Scene scene;
  scene.objects.push_back(pipeAt("pipe-1", {0.8, 0, 0}, 0.05));
  const Path path =
      planarPath({Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d(1, 0, 0)});
  const TruthCheckResult result = checkPathAgainstTruth(arm, scene, path, TruthCheckParams{});
  EXPECT_FALSE(result.collision_free());
  EXPECT_GT(result.colliding_states, 0u);
  EXPECT_EQ(result.collision_events, 1u);
  EXPECT_EQ(result.object, "pipe-1");
  EXPECT_EQ(result.link, "link_2");
  EXPECT_EQ(result.waypoint_index, 0u) << "q1 = 0 lies on the first segment";
  // Deepest when the pipe axis lies on link_2's axis: -(0.05 + 0.05).
  // Sampled states straddle q1 = 0 by up to half a step: at 0.8 m out that shifts link_2 by
  // < 3 mm sideways from the pipe axis, which the 5 mm bound covers.
  EXPECT_NEAR(result.min_clearance_m, -0.1, 0.005);
}

TEST(TruthCheck, SingleWaypointAndBadInput) {
  const RobotModel arm = loadRobot(robotFile("planar3.urdf"));
  scenes::Scene scene;
  scene.objects.push_back(sphereAt("ball", {0, 1.0, 0}, 0.1));
  const TruthCheckResult single =
      checkPathAgainstTruth(arm, scene, planarPath({Eigen::Vector3d(0, 0, 0)}), {});
  EXPECT_EQ(single.states_checked, 1u);
  EXPECT_NEAR(single.min_clearance_m, 1.0 - 0.1 - 0.05, kTol_m);

  struct Case {
    const char* description;
    Path path;
    TruthCheckParams params;
    const char* message_part;
  };
  Path renamed = planarPath({Eigen::Vector3d(0, 0, 0)});
  renamed.joint_names[1] = "elbow";
  TruthCheckParams zero_tol;
  zero_tol.clearance_tolerance_m = 0;
  const Case cases[] = {
      {"no waypoints", planarPath({}), {}, "the path has no waypoints"},
      {"other robot's joints", renamed, {}, "path's joints (joint_1,elbow,joint_3)"},
      {"waypoint out of limits",
       planarPath({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 3, 0)}),
       {},
       "waypoint 1: robot planar3: joint joint_2 value 3 is outside"},
      {"zero tolerance", planarPath({Eigen::Vector3d(0, 0, 0)}), zero_tol,
       "clearance_tolerance_m must be > 0, got 0"},
  };
  for (const Case& c : cases) {
    try {
      checkPathAgainstTruth(arm, scene, c.path, c.params);
      ADD_FAILURE() << c.description << ": no exception";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(c.message_part), std::string::npos)
          << c.description << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace artisan::planning
