/// `artisan check path.json --truth SCENE [--robot R]`: replays a planned path against the
/// ground-truth scene (exact signed distances) and reports the real minimum clearance.
///
/// Exit codes: 0 the path is collision-free against the truth; 2 some checked state collides
/// (the report says where); 1 bad input.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "artisan/common/error.h"
#include "artisan/planning/path_io.h"
#include "artisan/planning/robot_model.h"
#include "artisan/planning/truth_check.h"
#include "artisan/scenes/scene_file.h"
#include "command.h"

namespace artisan::cli {
namespace {

/// Exit code for an expected negative outcome (the path collides with the truth).
constexpr int kExitCollision = 2;

struct CheckOptions {
  std::string path;
  std::string truth;
  std::string robot;
  planning::TruthCheckParams params;
  bool json_output = false;
};

// The robot the path names: --robot if given, else the path's robot_file if it exists, else
// the bundled robot of that name.
std::filesystem::path robotFor(const CheckOptions& o, const planning::Path& path) {
  if (!o.robot.empty()) return planning::resolveRobot(o.robot, sourceDir());
  if (!path.robot_file.empty() && std::filesystem::is_regular_file(path.robot_file))
    return path.robot_file;
  return planning::resolveRobot(path.robot, sourceDir());
}

nlohmann::json finiteOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

void runCheck(const CheckOptions& o) {
  const planning::Path path = planning::loadPath(o.path);
  const planning::RobotModel robot = planning::loadRobot(robotFor(o, path));
  ARTISAN_THROW_UNLESS(robot.name() == path.robot, "check: ", o.path, " is a path for robot '",
                       path.robot, "', not for '", robot.name(), "'");
  const scenes::Scene scene = scenes::loadScene(scenes::resolveScene(o.truth, sourceDir()));
  const planning::TruthCheckResult r =
      planning::checkPathAgainstTruth(robot, scene, path, o.params);

  if (o.json_output) {
    nlohmann::json per_link = nlohmann::json::array();
    for (const auto& link : r.per_link)
      per_link.push_back({{"link", link.link},
                          {"min_clearance_m", finiteOrNull(link.min_clearance_m)},
                          {"object", link.object}});
    const nlohmann::json out = {
        {"scene", scene.name},
        {"robot", robot.name()},
        {"collision_free", r.collision_free()},
        {"min_clearance_m", finiteOrNull(r.min_clearance_m)},
        {"continuous_lower_bound_m", finiteOrNull(r.continuous_lower_bound_m)},
        {"clearance_tolerance_m", o.params.clearance_tolerance_m},
        {"at",
         {{"waypoint_index", r.waypoint_index},
          {"segment_fraction", r.segment_fraction},
          {"link", r.link},
          {"object", r.object}}},
        {"colliding_states", r.colliding_states},
        {"collision_events", r.collision_events},
        {"states_checked", r.states_checked},
        {"distance_queries", r.distance_queries},
        {"max_step_displacement_m", r.max_step_displacement_m},
        {"per_link", per_link}};
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("checked %zu states of %zu waypoints against scene %s (%zu objects), robot %s\n",
                r.states_checked, path.waypoints.size(), scene.name.c_str(), scene.objects.size(),
                robot.name().c_str());
    std::printf(
        "%s: minimum clearance %.4f m (accurate to %g m) between %s and %s, segment %zu at "
        "%.2f\n",
        r.collision_free() ? "collision-free" : "COLLIDES", r.min_clearance_m,
        o.params.clearance_tolerance_m, r.link.c_str(), r.object.c_str(), r.waypoint_index,
        r.segment_fraction);
    std::printf("continuous-motion lower bound %.4f m (links move <= %.4f m between states)\n",
                r.continuous_lower_bound_m, r.max_step_displacement_m);
    if (!r.collision_free())
      std::printf("%zu colliding states in %zu contact events\n", r.colliding_states,
                  r.collision_events);
    for (const auto& link : r.per_link)
      std::printf("  %-12s %8.4f m  %s\n", link.link.c_str(), link.min_clearance_m,
                  link.object.c_str());
  }
  if (!r.collision_free()) throw CLI::RuntimeError(kExitCollision);
}

void addCheckCommand(CLI::App& app) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Replay a path against the ground-truth scene: exact minimum clearance per link, "
      "collisions.\nLinks are their enclosing capsules, so the clearance is conservative.\n"
      "Exit code 0: collision-free; 2: collides with the truth; 1: bad input");
  cmd->add_option("path", o->path, "Path JSON (from `artisan plan`)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--truth", o->truth, "Ground-truth scene: bundled name (iodox, testbed) or file")
      ->required();
  cmd->add_option("--robot", o->robot,
                  "Robot URDF or bundled name (default: the robot the path names)");
  cmd->add_option("--tolerance", o->params.clearance_tolerance_m,
                  "Accuracy of each clearance, metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--max-displacement", o->params.max_link_displacement_m,
                  "Largest motion of any robot point between checked states, metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--max-joint-step", o->params.max_joint_step_rad,
                  "Largest change of any joint between checked states, rad")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--json", o->json_output, "Print the result as JSON");
  cmd->callback([o] { runCheck(*o); });
}

}  // namespace

ARTISAN_REGISTER_COMMAND(60, addCheckCommand);

}  // namespace artisan::cli
