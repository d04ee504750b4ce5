#include "artisan/planning/planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>

#include "artisan/common/error.h"

namespace artisan::planning {
namespace {

/// Test time budgets are multiplied by $ARTISAN_TEST_TIME_SCALE (default 1; scripts/
/// ci-sanitizers sets it for builds that run several times slower).
double testTimeScale() {
  const char* text = std::getenv("ARTISAN_TEST_TIME_SCALE");
  const double scale = text != nullptr ? std::atof(text) : 1.0;
  return scale >= 1.0 ? scale : 1.0;
}

std::string robotFile(const std::string& name) {
  return std::string(ARTISAN_SOURCE_DIR) + "/robots/" + name;
}

twin::WorldPrimitive pipe(const std::string& id, const Eigen::Vector3d& point, double radius_m,
                          double t0, double t1) {
  modeling::CylinderPrimitive cylinder;
  cylinder.axis_point_F = point;
  cylinder.axis_direction_F = Eigen::Vector3d::UnitZ();
  cylinder.radius_m = radius_m;
  cylinder.extent_min_m = t0;
  cylinder.extent_max_m = t1;
  twin::WorldPrimitive entry;
  entry.primitive.id = id;
  entry.primitive.shape = cylinder;
  entry.status = twin::Status::kAccepted;
  return entry;
}

// A vertical wall in the plane y = 0 from x = x0 to x1, z in [-1, 1] (normal +y).
twin::WorldPrimitive wall(const std::string& id, double x0, double x1) {
  modeling::PlanePrimitive plane;
  plane.normal_F = Eigen::Vector3d::UnitY();
  plane.offset_m = 0.0;
  plane.boundary_F = {{x0, 0, -1}, {x1, 0, -1}, {x1, 0, 1}, {x0, 0, 1}};
  twin::WorldPrimitive entry;
  entry.primitive.id = id;
  entry.primitive.shape = plane;
  entry.status = twin::Status::kAccepted;
  return entry;
}

// Every state along the path, at 1/10 of the planner's motion resolution, is collision-free:
// an independent check of the planner's answer.
void expectPathFree(const RobotModel& robot, const twin::CollisionWorld& world, const Path& path,
                    const PlannerParams& params, const std::string& description) {
  const twin::ObservedSpace* observed = params.observed_space.get();
  for (std::size_t i = 0; i + 1 < path.waypoints.size(); ++i) {
    const Eigen::VectorXd dq = path.waypoints[i + 1] - path.waypoints[i];
    const int steps =
        std::max(1, static_cast<int>(std::ceil(dq.norm() / (0.1 * params.motion_resolution_rad))));
    for (int k = 0; k <= steps; ++k) {
      const Eigen::VectorXd q = path.waypoints[i] + (static_cast<double>(k) / steps) * dq;
      const auto hit = findCollision(robot, world, q, params.check_self_collision, observed);
      ASSERT_FALSE(hit.has_value()) << description << ": segment " << i << " step " << k << " "
                                    << hit->link << " touches " << hit->obstacle << hit->other_link;
    }
  }
}

// The planar arm, stretched, sweeps through a pipe at x = 0.8: it must fold to pass it.
struct PlanarPipeProblem {
  RobotModel robot = loadRobot(robotFile("planar3.urdf"));
  twin::CollisionWorld world;
  PlanRequest request{Eigen::Vector3d(-1.5, 0, 0), Eigen::Vector3d(1.5, 0, 0)};
  PlanarPipeProblem() {
    twin::WorldModel model;
    model.primitives.push_back(pipe("pipe-1", {0.8, 0, 0}, 0.05, -1, 1));
    world = twin::buildCollisionWorld(model, twin::CollisionWorldParams{});
  }
};

TEST(Planner, PlanarArmFoldsAroundThePipe) {
  const PlanarPipeProblem problem;
  PlannerParams params;
  params.seed = 5;
  const PlanResult result = plan(problem.robot, problem.world, problem.request, params);
  ASSERT_TRUE(result.solved()) << result.reason;
  EXPECT_EQ(toString(result.status), "solved");
  ASSERT_GE(result.path.waypoints.size(), 3u) << "the straight line collides";
  EXPECT_EQ(result.path.waypoints.front(), problem.request.q_start);
  EXPECT_EQ(result.path.waypoints.back(), problem.request.q_goal);
  EXPECT_EQ(result.path.joint_names, problem.robot.jointNames());
  EXPECT_EQ(result.path.robot, "planar3");
  EXPECT_EQ(result.path.planner, "RRTConnect");
  EXPECT_LE(result.path.waypoints.size(), result.raw_waypoints + 1);
  EXPECT_NEAR(result.path_length_rad, pathLength(result.path), 1e-12);
  expectPathFree(problem.robot, problem.world, result.path, params, "RRTConnect");
}

TEST(Planner, SameSeedGivesTheSamePath) {
  const PlanarPipeProblem problem;
  PlannerParams params;
  params.seed = 17;
  const PlanResult first = plan(problem.robot, problem.world, problem.request, params);
  const PlanResult second = plan(problem.robot, problem.world, problem.request, params);
  ASSERT_TRUE(first.solved() && second.solved());
  ASSERT_EQ(first.path.waypoints.size(), second.path.waypoints.size());
  for (std::size_t i = 0; i < first.path.waypoints.size(); ++i)
    EXPECT_EQ(first.path.waypoints[i], second.path.waypoints[i]) << "waypoint " << i;
}

TEST(Planner, StartOrGoalInCollisionIsAResultNamingLinkAndObstacle) {
  const PlanarPipeProblem problem;
  // Stretched along +x, link_2 (x from 0.5 to 0.9) runs through the pipe at x = 0.8.
  const Eigen::Vector3d through_pipe(0, 0, 0);
  struct Case {
    const char* description;
    PlanRequest request;
    PlanStatus status;
    const char* reason;
  };
  const Case cases[] = {
      {"start",
       {through_pipe, problem.request.q_goal},
       PlanStatus::kStartInCollision,
       "start in collision: link_2 touches pipe-1"},
      {"goal",
       {problem.request.q_start, through_pipe},
       PlanStatus::kGoalInCollision,
       "goal in collision: link_2 touches pipe-1"},
      {"self",
       {Eigen::Vector3d(0.5, 2.8, 2.8), problem.request.q_goal},
       PlanStatus::kStartInCollision,
       "start in collision: link_1 touches link_3 (self-collision)"},
  };
  for (const Case& c : cases) {
    const PlanResult result = plan(problem.robot, problem.world, c.request, PlannerParams{});
    EXPECT_EQ(result.status, c.status) << c.description;
    EXPECT_EQ(result.reason, c.reason) << c.description;
    ASSERT_TRUE(result.collision.has_value()) << c.description;
    EXPECT_TRUE(result.path.waypoints.empty()) << c.description;
  }
}

TEST(Planner, UnreachableGoalTimesOut) {
  // A wall along +x from x = 0.1 outwards: the arm (joint_1 limited to +-2.8 rad) cannot get
  // from y < 0 to y > 0 at all.
  const RobotModel robot = loadRobot(robotFile("planar3.urdf"));
  twin::WorldModel model;
  model.primitives.push_back(wall("wall-1", 0.1, 3.0));
  const twin::CollisionWorld world = twin::buildCollisionWorld(model, twin::CollisionWorldParams{});
  PlannerParams params;
  params.timeout_s = 0.3;  // a budget, not an assertion on speed
  const PlanResult result =
      plan(robot, world, {Eigen::Vector3d(-1.0, 0, 0), Eigen::Vector3d(1.0, 0, 0)}, params);
  EXPECT_EQ(result.status, PlanStatus::kTimeout);
  EXPECT_NE(result.reason.find("no solution within"), std::string::npos) << result.reason;
  EXPECT_TRUE(result.path.waypoints.empty());
}

TEST(Planner, BadInputThrows) {
  const PlanarPipeProblem problem;
  struct Case {
    const char* description;
    PlanRequest request;
    PlannerParams params;
    const char* message_part;
  };
  PlannerParams unknown;
  unknown.planner = "AStar";
  PlannerParams zero_timeout;
  zero_timeout.timeout_s = 0;
  PlannerParams zero_seed;
  zero_seed.seed = 0;
  const Case cases[] = {
      {"unknown planner", problem.request, unknown, "unknown planner 'AStar' (known: BITstar"},
      {"zero timeout", problem.request, zero_timeout, "timeout_s must be > 0, got 0"},
      {"zero seed", problem.request, zero_seed, "seed must be > 0"},
      {"NaN start",
       {Eigen::Vector3d(0, NAN, 0), problem.request.q_goal},
       {},
       "joint_2 value is not finite"},
      {"goal outside limits",
       {problem.request.q_start, Eigen::Vector3d(0, 0, 3.5)},
       {},
       "joint_3 value 3.5 is outside its limits"},
      {"wrong size",
       {Eigen::VectorXd::Zero(6), problem.request.q_goal},
       {},
       "has 3 joints, got a configuration of 6 values"},
  };
  for (const Case& c : cases) {
    try {
      plan(problem.robot, problem.world, c.request, c.params);
      ADD_FAILURE() << c.description << ": no exception";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(c.message_part), std::string::npos)
          << c.description << ": " << e.what();
    }
  }
}

// Conformance: every selectable planner solves the pipe problem with a valid path.
TEST(Planner, EveryPlannerSolvesThePipeProblem) {
  const PlanarPipeProblem problem;
  for (const std::string& name : plannerNames()) {
    PlannerParams params;
    params.planner = name;
    // A budget, not a speed assertion: optimizing planners (RRTstar, PRM, BITstar) use all of
    // it. Sanitizer builds run 3-5x slower and scale it (ARTISAN_TEST_TIME_SCALE).
    params.timeout_s = 1.0 * testTimeScale();
    params.seed = 3;
    const PlanResult result = plan(problem.robot, problem.world, problem.request, params);
    ASSERT_TRUE(result.solved()) << name << ": " << result.reason;
    EXPECT_EQ(result.path.planner, name);
    EXPECT_EQ(result.path.waypoints.front(), problem.request.q_start) << name;
    EXPECT_EQ(result.path.waypoints.back(), problem.request.q_goal) << name;
    expectPathFree(problem.robot, problem.world, result.path, params, name);
  }
}

TEST(Planner, SixAxisArmPlansOverAPipeRack) {
  RobotModel arm = loadRobot(robotFile("artisan_arm.urdf"));
  arm.setBasePose(basePoseFromXyzYaw(0, 0, 0.1, 0));
  twin::WorldModel model;
  // Floor at z = 0 under the arm, and a horizontal pipe in front of it at shoulder height.
  modeling::PlanePrimitive floor;
  floor.normal_F = Eigen::Vector3d::UnitZ();
  floor.boundary_F = {{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}};
  twin::WorldPrimitive floor_entry{{"pl-floor", floor}, twin::Status::kAccepted, {}};
  model.primitives.push_back(floor_entry);
  modeling::CylinderPrimitive rack;
  rack.axis_point_F = {0.7, 0, 0.9};
  rack.axis_direction_F = Eigen::Vector3d::UnitY();
  rack.radius_m = 0.08;
  rack.extent_min_m = -1.0;
  rack.extent_max_m = 1.0;
  model.primitives.push_back({{"cyl-rack", rack}, twin::Status::kCandidate, {}});
  twin::CollisionWorldParams world_params;
  world_params.safety_margin_m = 0.01;
  const twin::CollisionWorld world = twin::buildCollisionWorld(model, world_params);

  // From reaching under the pipe (forward, low) to reaching over it.
  Eigen::VectorXd q_start(6), q_goal(6);
  q_start << 0.0, 1.2, 0.9, 0.0, 0.6, 0.0;
  q_goal << 0.0, 0.5, 0.4, 0.0, 0.3, 0.0;
  PlannerParams params;
  params.seed = 9;
  ASSERT_FALSE(findCollision(arm, world, q_start, true).has_value());
  ASSERT_FALSE(findCollision(arm, world, q_goal, true).has_value());
  const PlanResult result = plan(arm, world, {q_start, q_goal}, params);
  ASSERT_TRUE(result.solved()) << result.reason;
  EXPECT_TRUE(result.path.X_WB.isApprox(arm.X_WB()));
  expectPathFree(arm, world, result.path, params, "artisan_arm");
}

// A sensor 3 m above the planar arm's plane looks down at a floor 0.3 m below it; a shelf at
// z = 1 (x 0.55..1.3 m, y +-0.25 m) hides the floor under it from x 0.62 to 1.75 m. Nothing is
// in the world model, so without the observed space the arm sweeps straight through the
// shelf's shadow; with it, it must fold to keep link_2 and link_3 out of the unseen space.
std::shared_ptr<twin::ObservedSpace> shelfShadowView() {
  const Eigen::Vector3d p_WS(0.4, 0.0, 3.0);
  modeling::RangeImage image;
  image.width = image.height = 161;
  image.p_FS = p_WS;
  const double t = std::tan(0.7);
  for (int r = 0; r < image.height; ++r) {
    for (int c = 0; c < image.width; ++c) {
      const Eigen::Vector3d d =
          Eigen::Vector3d(t * (2.0 * c / 160 - 1.0), t * (2.0 * r / 160 - 1.0), -1.0).normalized();
      const double to_shelf = (1.0 - p_WS.z()) / d.z();
      const Eigen::Vector3d on_shelf = p_WS + to_shelf * d;
      const bool shelf =
          on_shelf.x() >= 0.55 && on_shelf.x() <= 1.3 && std::abs(on_shelf.y()) <= 0.25;
      image.ray_F.push_back(d.cast<float>());
      image.range_m.push_back(static_cast<float>(shelf ? to_shelf : (-0.3 - p_WS.z()) / d.z()));
    }
  }
  auto space = std::make_shared<twin::ObservedSpace>();
  space->addView(image, 0.005);
  return space;
}

TEST(Planner, MovingLinksStayInTheObservedSpace) {
  const RobotModel robot = loadRobot(robotFile("planar3.urdf"));
  const twin::CollisionWorld world = twin::buildCollisionWorld(twin::WorldModel{}, {});
  const PlanRequest request{Eigen::Vector3d(-1.5, 0, 0), Eigen::Vector3d(1.5, 0, 0)};
  PlannerParams params;
  params.seed = 3;
  // Without it: nothing in the world, the straight line (through q = 0, stretched along +x).
  const PlanResult blind = plan(robot, world, request, params);
  ASSERT_TRUE(blind.solved()) << blind.reason;
  EXPECT_EQ(blind.path.waypoints.size(), 2u);
  EXPECT_FALSE(findCollision(robot, world, Eigen::Vector3d::Zero(), true).has_value());

  params.observed_space = shelfShadowView();
  const auto hidden =
      findCollision(robot, world, Eigen::Vector3d::Zero(), true, params.observed_space.get());
  ASSERT_TRUE(hidden.has_value());
  EXPECT_EQ(hidden->link, "link_2");  // link_1 (x 0..0.5 m) is seen, link_2 reaches the shadow
  EXPECT_EQ(hidden->obstacle, twin::kUnobservedSpaceId);
  const PlanResult seen = plan(robot, world, request, params);
  ASSERT_TRUE(seen.solved()) << seen.reason;
  EXPECT_GE(seen.path.waypoints.size(), 3u) << "the straight line crosses the shadow";
  expectPathFree(robot, world, seen.path, params, "observed space");

  // A goal in the shadow is a result naming the link, as a goal in collision is.
  const PlanResult into = plan(robot, world, {request.q_start, Eigen::Vector3d::Zero()}, params);
  EXPECT_EQ(into.status, PlanStatus::kGoalInCollision);
  EXPECT_EQ(into.reason, "goal in collision: link_2 touches unobserved space");
}

}  // namespace
}  // namespace artisan::planning
