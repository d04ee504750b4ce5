/// `artisan plan world.json --robot R --base x,y,z,yaw --start q --goal q
///  [--obstacle-points cloud.ply] [--observed scan.pcd...] -o path.json`:
/// OMPL planning for a robot arm against the world model's FCL collision world.
///
/// Exit codes: 0 a path was found (and written with -o); 2 no path (start or goal in
/// collision, or no solution within the time budget; the reason is printed); 1 bad input.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "artisan/common/error.h"
#include "artisan/common/ply_io.h"
#include "artisan/planning/path_io.h"
#include "artisan/planning/planner.h"
#include "artisan/planning/robot_model.h"
#include "artisan/twin/collision_world.h"
#include "artisan/twin/world_model.h"
#include "cli_util.h"
#include "command.h"
#include "model_views.h"

namespace artisan::cli {
namespace {

/// Exit code for an expected negative outcome (no path found).
constexpr int kExitNoPath = 2;

struct PlanOptions {
  std::string world;
  std::string robot = "arm";
  std::string base = "0,0,0,0";
  std::string start, goal;
  std::string output;
  planning::PlannerParams planner;
  twin::CollisionWorldParams collision;
  std::string obstacle_points;   ///< .ply/.pcd cloud: each point becomes a sphere obstacle
  double point_radius_m = 0.05;  ///< radius of those spheres
  /// Scans (PCD frames, grouped by pose): the robot may only move where they saw empty space.
  std::vector<std::string> observed;
  bool accepted_only = false;
  bool no_simplify = false;
  bool json_output = false;
};

Eigen::VectorXd toVector(const std::vector<double>& values) {
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

void runPlan(PlanOptions o) {
  const twin::WorldModel world = twin::loadWorld(o.world);
  o.collision.include_candidates = !o.accepted_only;
  std::vector<Eigen::Vector3d> points_W;
  if (!o.obstacle_points.empty()) points_W = readCloudPoints(o.obstacle_points);
  const twin::CollisionWorld collision =
      points_W.empty() ? twin::buildCollisionWorld(world, o.collision)
                       : twin::buildCollisionWorld(world, o.collision, points_W, o.point_radius_m);
  if (!o.observed.empty()) o.planner.observed_space = observedSpaceFromScans(o.observed);

  planning::RobotModel robot = planning::loadRobot(planning::resolveRobot(o.robot, sourceDir()));
  const auto base = parseNumberList(o.base, 4, "--base");
  robot.setBasePose(planning::basePoseFromXyzYaw(base[0], base[1], base[2], base[3]));
  const planning::PlanRequest request{toVector(parseNumberList(o.start, robot.dof(), "--start")),
                                      toVector(parseNumberList(o.goal, robot.dof(), "--goal"))};
  o.planner.simplify = !o.no_simplify;
  const planning::PlanResult result = planning::plan(robot, collision, request, o.planner);
  if (result.solved() && !o.output.empty()) planning::savePath(result.path, o.output);

  if (o.json_output) {
    nlohmann::json out = {
        {"status", planning::toString(result.status)},
        {"reason", result.reason},
        {"robot", robot.name()},
        {"planner", o.planner.planner},
        {"seed", o.planner.seed},
        {"obstacles", collision.size()},
        {"obstacle_points", points_W.size()},
        {"observed_views",
         o.planner.observed_space != nullptr ? o.planner.observed_space->views() : 0},
        {"planning_time_s", result.planning_time_s},
        {"simplification_time_s", result.simplification_time_s}};
    if (result.collision) {
      out["collision"] = {{"link", result.collision->link},
                          {"obstacle", result.collision->obstacle},
                          {"other_link", result.collision->other_link}};
    }
    if (result.solved()) {
      out["waypoints"] = result.path.waypoints.size();
      out["raw_waypoints"] = result.raw_waypoints;
      out["path_length_rad"] = result.path_length_rad;
      out["output"] = o.output;
    }
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf(
        "world: %zu obstacles (%zu of them points from %s; %zu quadrics not modelled); robot %s, "
        "%zu joints\n",
        collision.size(), points_W.size(),
        o.obstacle_points.empty() ? "no cloud" : o.obstacle_points.c_str(),
        collision.skippedQuadrics(), robot.name().c_str(), robot.dof());
    if (o.planner.observed_space != nullptr) {
      std::printf(
          "observed space: %zu view(s); every moving link must stay where they saw empty space\n",
          o.planner.observed_space->views());
    }
    if (result.solved()) {
      std::printf("%s\n", result.reason.c_str());
    } else {
      std::printf("no path (%s): %s\n", planning::toString(result.status).c_str(),
                  result.reason.c_str());
    }
    if (result.solved()) {
      std::printf("path: %zu waypoints (%zu before simplification), %.3f rad in joint space\n",
                  result.path.waypoints.size(), result.raw_waypoints, result.path_length_rad);
      if (!o.output.empty()) std::printf("wrote %s\n", o.output.c_str());
    }
  }
  if (!result.solved()) throw CLI::RuntimeError(kExitNoPath);
}

void addPlanCommand(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plan",
      "Plan a collision-free joint-space path for a robot arm in a world model (OMPL + FCL).\n"
      "Exit code 0: path found; 2: no path (start/goal in collision or timeout); 1: bad input");
  cmd->add_option("world", o->world, "World model JSON (from `artisan model`)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--robot", o->robot,
                  "Robot URDF file, or a bundled robot: arm (6-DOF artisan_arm), planar3")
      ->capture_default_str();
  cmd->add_option("--base", o->base, "Robot base pose in the world: x,y,z (m),yaw (rad)")
      ->capture_default_str();
  cmd->add_option("--obstacle-points", o->obstacle_points,
                  "Point cloud (.ply or .pcd, in the world's frame) whose points are obstacles, "
                  "e.g. the scan returns no primitive explains (`artisan model "
                  "--unexplained-points`)");
  cmd->add_option("--point-radius", o->point_radius_m,
                  "Radius of the sphere around each obstacle point, metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option(
         "--observed", o->observed,
         "Scans (PCD frames; frames of one pose are averaged into one view) whose rays "
         "define the free space: every moving link must stay where some view saw empty space "
         "(not behind what it hit, not outside its field of view). Conflicts are "
         "reported as contact with \"unobserved space\"")
      ->check(CLI::ExistingFile);
  cmd->add_option("--start", o->start, "Start configuration q1,...,qn (rad)")->required();
  cmd->add_option("--goal", o->goal, "Goal configuration q1,...,qn (rad)")->required();
  cmd->add_option("-o,--output", o->output, "Write the path JSON here (when a path is found)");
  std::string planners;
  for (const auto& name : planning::plannerNames())
    planners.append(planners.empty() ? "" : ", ").append(name);
  cmd->add_option("--planner", o->planner.planner, std::string("OMPL planner: ").append(planners))
      ->capture_default_str();
  cmd->add_option("--timeout", o->planner.timeout_s, "Planning time budget, seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--seed", o->planner.seed, "Random seed (> 0): same seed, same path")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--resolution", o->planner.motion_resolution_rad,
                  "Largest joint-space step between checked states along a motion, rad")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--range", o->planner.range_rad,
                  "Tree extension range, rad (0: the planner's default)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--simplify-timeout", o->planner.simplify_timeout_s,
                  "Time budget for shortcutting the path, seconds")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--no-simplify", o->no_simplify, "Keep the planner's raw path");
  cmd->add_flag(
      "--no-self-collision", [o](std::int64_t) { o->planner.check_self_collision = false; },
      "Do not check link against link");
  cmd->add_option("--margin", o->collision.safety_margin_m,
                  "Safety margin added around every obstacle, metres")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--sigma-factor", o->collision.radius_sigma_factor,
                  "Inflate each cylinder by this many sigmas of its fitted radius")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--plane-thickness", o->collision.plane_thickness_m,
                  "Depth of the box behind each fitted plane, metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--accepted-only", o->accepted_only,
                "Only accepted primitives are obstacles (default: candidates too; rejected never)");
  cmd->add_flag("--json", o->json_output, "Print the result as JSON");
  cmd->callback([o] { runPlan(*o); });
}

}  // namespace

ARTISAN_REGISTER_COMMAND(50, addPlanCommand);

}  // namespace artisan::cli
