// An unreachable planning goal is a result with a reason, within the time limit
// (planning/planner.h); bad configurations are artisan::Error.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>

#include "artisan/common/error.h"
#include "artisan/planning/path_io.h"
#include "artisan/planning/planner.h"
#include "artisan/twin/collision_world.h"
#include "hostile.h"

namespace artisan::reliability {
namespace {

planning::RobotModel planarArm() {
  return planning::loadRobot(std::string(ARTISAN_SOURCE_DIR) + "/robots/planar3.urdf");
}

// A wall in the plane y = 0 from x = 0.1 to 3 m: the planar arm (base at the origin) cannot
// swing from y < 0 to y > 0 past it.
twin::CollisionWorld wallWorld() {
  modeling::PlanePrimitive plane;
  plane.normal_F = Eigen::Vector3d::UnitY();
  plane.boundary_F = {{0.1, 0, -1}, {3, 0, -1}, {3, 0, 1}, {0.1, 0, 1}};
  twin::WorldPrimitive wall;
  wall.primitive.id = "wall-1";
  wall.primitive.shape = plane;
  wall.status = twin::Status::kAccepted;
  twin::WorldModel model;
  model.primitives.push_back(wall);
  return twin::buildCollisionWorld(model, {});
}

TEST(HostilePlan, UnreachableGoalIsNoSolutionWithAReasonWithinTheTimeLimit) {
  const planning::RobotModel robot = planarArm();
  const twin::CollisionWorld world = wallWorld();
  planning::PlannerParams params;
  params.timeout_s = 0.5;
  for (const char* planner : {"RRTConnect", "PRM"}) {
    SCOPED_TRACE(planner);
    params.planner = planner;
    const auto t0 = std::chrono::steady_clock::now();
    const planning::PlanResult result =
        planning::plan(robot, world, {Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(1, 0, 0)}, params);
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(result.status, planning::PlanStatus::kTimeout);
    EXPECT_FALSE(result.reason.empty());
    EXPECT_TRUE(result.path.waypoints.empty());
    // The budget is honoured: generous slack for setup and a loaded (sanitizer) machine, but a
    // planner that ignored the limit would run for ever.
    constexpr double kSlack_s = 20.0;
    EXPECT_LT(wall_s, params.timeout_s + kSlack_s);
  }
}

TEST(HostilePlan, BadConfigurationsAreErrors) {
  const planning::RobotModel robot = planarArm();
  const twin::CollisionWorld world = wallWorld();
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* description;
    Eigen::VectorXd start, goal;
    double timeout_s;
  };
  const Case cases[] = {
      {"NaN goal", Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(nan, 0, 0), 0.5},
      {"infinite start", Eigen::Vector3d(inf, 0, 0), Eigen::Vector3d(1, 0, 0), 0.5},
      {"wrong size", Eigen::Vector2d(0, 0), Eigen::Vector3d(1, 0, 0), 0.5},
      {"outside the joint limits", Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(100, 0, 0), 0.5},
      {"zero timeout", Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(1, 0, 0), 0.0},
      {"NaN timeout", Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(1, 0, 0), nan},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.description);
    planning::PlannerParams params;
    params.timeout_s = c.timeout_s;
    EXPECT_THROW((void)planning::plan(robot, world, {c.start, c.goal}, params), Error);
  }
}

// A number that overflows a double (json::out_of_range 406) is an artisan::Error, and a
// version of 4294967297 is not taken for 1 (it once wrapped through get<int>()).
TEST(HostilePath, MalformedPathFilesAreArtisanErrors) {
  const std::string overflow = R"({"format":"artisan-path","version":1,"waypoints":[[1e999]]})";
  const std::string wrapped = R"({"format":"artisan-path","version":4294967297,"waypoints":[]})";
  for (const std::string& text : {overflow, wrapped}) {
    SCOPED_TRACE(text);
    EXPECT_THROW((void)planning::pathFromJson(text, "p.json"), Error);
  }
}

}  // namespace
}  // namespace artisan::reliability
