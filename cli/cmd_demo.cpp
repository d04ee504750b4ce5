/// `artisan demo [-o DIR]`: the whole chain on a bundled scene, end to end:
/// scene -> simulated frame sequence -> reconstruction -> world.json + exports -> FCL world ->
/// OMPL plan for the arm -> check of that path against the ground truth -> report.
///
/// Nothing downstream of the scan reads the ground truth except the two steps that exist to
/// score against it: the evaluation (recovered vs true radius) and the truth check of the path.
/// The robot's base placement and goal are chosen from the reconstructed model only.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "artisan/common/atomic_file.h"
#include "artisan/common/cancel.h"
#include "artisan/common/convex_hull.h"
#include "artisan/common/error.h"
#include "artisan/modeling/reconstruct.h"
#include "artisan/modeling/unexplained.h"
#include "artisan/planning/path_io.h"
#include "artisan/planning/planner.h"
#include "artisan/planning/robot_model.h"
#include "artisan/planning/truth_check.h"
#include "artisan/scenes/scene_file.h"
#include "artisan/sensorsim/scanner.h"
#include "artisan/twin/collision_world.h"
#include "artisan/twin/evaluation.h"
#include "artisan/twin/export.h"
#include "artisan/twin/observed_space.h"
#include "artisan/twin/world_model.h"
#include "cli_util.h"
#include "command.h"

namespace artisan::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct DemoOptions {
  std::string scene = "iodox";
  std::string view;
  std::string out_dir = "artisan-demo";
  std::string robot;
  int frames = 16;
  std::uint64_t seed = 1;
  double noise_sigma_m = -1.0;  // < 0: the scanner's default
  double plan_timeout_s = 10.0;
  bool json_output = false;
  /// Plan through the space the model leaves empty, seen or not (for comparisons): by default
  /// the arm stays where the scan saw empty space (twin/observed_space.h).
  bool unobserved_is_free = false;
};

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void say(const DemoOptions& o, const char* format, auto... args) {
  if (!o.json_output) {
    std::printf(format, args...);
    std::fflush(stdout);
  }
}

twin::WorldModel toWorld(const modeling::ModelResult& result,
                         const std::vector<std::string>& scans) {
  twin::WorldModel world;
  for (const auto& p : result.primitives) {
    twin::WorldPrimitive wp;
    wp.primitive = p;
    wp.source_scans = scans;
    world.primitives.push_back(wp);
  }
  twin::connectPipes(world);
  return world;
}

/// The height of the floor under (x, y): of the horizontal planes below the sensor (normal
/// within 14 degrees of z) whose boundary encloses (x, y) seen from above, the one with the
/// most points; none when no such plane does (the scan saw no floor there to stand on).
std::optional<double> floorUnder(const twin::WorldModel& world, const Eigen::Vector3d& p_WS,
                                 double x, double y) {
  std::optional<double> floor_z;
  std::size_t most = 0;
  for (const auto& wp : world.primitives) {
    const auto* plane = std::get_if<modeling::PlanePrimitive>(&wp.primitive.shape);
    if (plane == nullptr || std::abs(plane->normal_F.z()) < 0.97) continue;
    const double z = plane->offset_m / plane->normal_F.z();
    if (z >= p_WS.z() || wp.primitive.point_count <= most) continue;
    // Inside the boundary (a convex polygon), seen from above.
    if (plane->boundary_F.size() < 3) continue;
    std::vector<Eigen::Vector2d> outline;
    for (const Eigen::Vector3d& b : plane->boundary_F) outline.emplace_back(b.x(), b.y());
    if (!insideConvexPolygon2d(outline, Eigen::Vector2d(x, y))) continue;
    floor_z = z;
    most = wp.primitive.point_count;
  }
  return floor_z;
}

/// The cylinders the arm may approach, in order of preference: those of pipe size (radius <=
/// kMaxPipeRadius_m: 8" insulated lines) before the others (tanks), each group by point count,
/// most first.
std::vector<int> targetCylinders(const twin::WorldModel& world) {
  constexpr double kMaxPipeRadius_m = 0.15;
  std::vector<int> targets;
  for (std::size_t i = 0; i < world.primitives.size(); ++i) {
    if (std::holds_alternative<modeling::CylinderPrimitive>(world.primitives[i].primitive.shape))
      targets.push_back(static_cast<int>(i));
  }
  const auto key = [&](int i) {
    const auto& p = world.primitives[static_cast<std::size_t>(i)].primitive;
    const bool is_pipe =
        std::get<modeling::CylinderPrimitive>(p.shape).radius_m <= kMaxPipeRadius_m;
    return std::pair{!is_pipe, -static_cast<std::int64_t>(p.point_count)};
  };
  std::stable_sort(targets.begin(), targets.end(), [&](int a, int b) { return key(a) < key(b); });
  return targets;
}

struct Placement {
  bool ok = false;
  int target = -1;  ///< the cylinder approached (index in the world model)
  std::string reason;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q_start, q_goal;
  double goal_tool_to_pipe_m = 0.0;
};

Eigen::Vector3d cylinderMid(const modeling::CylinderPrimitive& c) {
  return c.axis_point_F + c.axis_direction_F * (0.5 * (c.extent_min_m + c.extent_max_m));
}

double distanceToCylinderSurface(const modeling::CylinderPrimitive& c, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = c.axis_direction_F.normalized();
  const Eigen::Vector3d v = p - c.axis_point_F;
  const double t = std::clamp(v.dot(d), c.extent_min_m, c.extent_max_m);
  const Eigen::Vector3d radial = v - v.dot(d) * d;
  const double along_out = std::abs(v.dot(d) - t);
  return std::hypot(std::max(radial.norm() - c.radius_m, 0.0), along_out);
}

/// Chooses, from the reconstructed model only, where the arm stands (on the floor between the
/// scanner and cylinder `target`, or around it), a start configuration (the middle of the
/// joint ranges) and a goal whose tool point is nearest the target.
Placement placeRobot(planning::RobotModel& robot, const twin::CollisionWorld& world,
                     const twin::ObservedSpace* observed, const twin::WorldModel& model, int target,
                     const Eigen::Isometry3d& X_WS, std::uint64_t seed) {
  Placement placement;
  placement.target = target;
  const auto& pipe =
      std::get<modeling::CylinderPrimitive>(model.primitives[target].primitive.shape);
  const Eigen::Vector3d p_WS = X_WS.translation();
  const Eigen::Vector3d mid = cylinderMid(pipe);
  Eigen::Vector3d towards(mid.x() - p_WS.x(), mid.y() - p_WS.y(), 0.0);
  const double horizontal = towards.norm();
  towards /= std::max(horizontal, 1e-9);
  const double yaw = std::atan2(towards.y(), towards.x());
  const Eigen::VectorXd lower = robot.lowerLimits(), upper = robot.upperLimits();
  Eigen::VectorXd q_mid = 0.5 * (lower + upper);
  auto clearance = [&](const Eigen::VectorXd& q) {
    const auto posed = robot.posedCapsules(q);
    return world.minimumDistance(posed.capsules_W).distance_m;
  };
  auto free = [&](const Eigen::VectorXd& q, double margin_m) {
    return !planning::findCollision(robot, world, q, true, observed).has_value() &&
           clearance(q) >= margin_m;
  };
  // Walk from the scanner towards the pipe; stand at the nearest free spot within reach, on the
  // floor the scan saw there. None on that line (something stands there, or the scan did not
  // see the space the arm would take): around the pipe's middle, nearest rings first, facing it.
  constexpr double kStep_m = 0.1;
  constexpr double kStandOff_m = 0.6;  // base-to-pipe-surface horizontal distance aimed at
  std::vector<std::pair<Eigen::Vector3d, double>> spots;  // base position, yaw
  for (double s = std::max(horizontal - pipe.radius_m - kStandOff_m, 0.0); s >= 0.0; s -= kStep_m) {
    spots.emplace_back(p_WS + towards * s, yaw);
  }
  constexpr int kRingSpots = 24;
  for (const double stand_off_m : {0.4, 0.6, 0.8, 1.0, 1.2}) {
    for (int k = 0; k < kRingSpots; ++k) {
      const double a = yaw + std::numbers::pi + 2.0 * std::numbers::pi * k / kRingSpots;
      const double d = pipe.radius_m + stand_off_m;
      spots.emplace_back(Eigen::Vector3d(mid.x() + d * std::cos(a), mid.y() + d * std::sin(a), 0.0),
                         a - std::numbers::pi);
    }
  }
  bool placed = false;
  for (const auto& [p_WB, spot_yaw] : spots) {
    const std::optional<double> floor_z = floorUnder(model, p_WS, p_WB.x(), p_WB.y());
    if (!floor_z) continue;  // no floor seen here to stand on
    robot.setBasePose(planning::basePoseFromXyzYaw(p_WB.x(), p_WB.y(), *floor_z + 0.05, spot_yaw));
    if (free(q_mid, 0.05)) {
      placed = true;
      break;
    }
  }
  if (!placed) {
    placement.reason =
        "no collision-free base position on a seen floor between the scanner and the pipe or "
        "around it";
    return placement;
  }
  placement.X_WB = robot.X_WB();
  placement.q_start = q_mid;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double best = std::numeric_limits<double>::infinity();
  const std::size_t tool_link = robot.links().size() - 1;
  for (int i = 0; i < 3000; ++i) {
    Eigen::VectorXd q(robot.dof());
    for (Eigen::Index j = 0; j < q.size(); ++j) q[j] = lower[j] + unit(rng) * (upper[j] - lower[j]);
    const Eigen::Vector3d p_tool = robot.linkPoses(q)[tool_link].translation();
    const double d = distanceToCylinderSurface(pipe, p_tool);
    if (d >= best || !free(q, 0.05)) continue;
    best = d;
    placement.q_goal = q;
  }
  if (!std::isfinite(best)) {
    placement.reason = "no collision-free goal configuration found among 3000 samples";
    return placement;
  }
  placement.goal_tool_to_pipe_m = best;
  placement.ok = true;
  return placement;
}

void runDemo(const DemoOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  const fs::path out = fs::absolute(o.out_dir);
  OutputGuard guard;  // Ctrl-C, --time-limit or an error: no partial demo folder is left
  guard.directory(out);
  ensureDirectory(out);
  ensureDirectory(out / "scans");
  json report;

  // 1. Ground truth.
  const fs::path scene_path = scenes::resolveScene(o.scene, sourceDir());
  const scenes::Scene scene = scenes::loadScene(scene_path);
  const scenes::SensorPose& pose = scenes::findSensorPose(scene, o.view);
  say(o, "artisan demo: scene '%s' (%zu objects) from %s\n", scene.name.c_str(),
      scene.objects.size(), scene_path.c_str());

  // 2. Simulated scans.
  auto t0 = std::chrono::steady_clock::now();
  sensorsim::ScannerParams scanner_params;
  if (o.noise_sigma_m >= 0) scanner_params.noise.range_sigma_m = o.noise_sigma_m;
  const sensorsim::Scanner scanner(scene, scanner_params);
  const auto frames = scanner.scanSequence(pose.X_WS, o.frames, o.seed);
  std::vector<OrganizedScan> scans;
  std::vector<std::string> scan_files;
  for (const auto& frame : frames) {
    char stem[32];
    std::snprintf(stem, sizeof stem, "frame-%03d", frame.frame_index);
    const auto files = sensorsim::saveFrame(out / "scans", stem, frame, scanner_params);
    scans.push_back(frame.scan);
    scan_files.push_back(files.pcd.string());
  }
  const double t_scan = secondsSince(t0);
  say(o, "  scan:   %d frames of %dx%d from pose '%s', sigma %.3f m  (%.2f s) -> %s\n", o.frames,
      scanner_params.width, scanner_params.height, pose.name.c_str(),
      scanner_params.noise.range_sigma_m, t_scan, (out / "scans").c_str());

  throwIfCancelled("demo");
  // 3. Reconstruction (the modeling core sees the scans only).
  t0 = std::chrono::steady_clock::now();
  const modeling::ModelResult model = modeling::reconstruct(scans, {});
  const double t_model = secondsSince(t0);
  twin::WorldModel world = toWorld(model, scan_files);
  twin::saveWorld(world, out / "world.json");
  std::size_t planes = 0, cylinders = 0;
  for (const auto& p : model.primitives) {
    planes += std::holds_alternative<modeling::PlanePrimitive>(p.shape) ? 1 : 0;
    cylinders += std::holds_alternative<modeling::CylinderPrimitive>(p.shape) ? 1 : 0;
  }
  say(o, "  model:  %zu planes, %zu cylinders, %zu rejected candidates  (%.2f s) -> %s\n", planes,
      cylinders, model.rejected.size(), t_model, (out / "world.json").c_str());

  throwIfCancelled("demo");
  // 4. Exports.
  twin::exportUrdf(world, out / "world.urdf");
  twin::exportSdf(world, out / "world.sdf");
  twin::exportMjcf(world, out / "world.mjcf.xml");
  const bool has_solids = !twin::worldSolids(world).empty();
  if (has_solids) twin::exportMesh(world, out / "world.obj");
  say(o, "  export: world.urdf, world.sdf, world.mjcf.xml%s\n", has_solids ? ", world.obj" : "");

  // 5. Accuracy against the ground truth.
  const twin::EvaluationReport eval = twin::evaluateCylinders(
      world, scene,
      twin::countLabelPixels(frames.front().label, frames.front().scan.width,
                             frames.front().scan.height, scene.objects.size()));
  say(o, "  pipes (visible in the scan; radius recovered vs true):\n");
  // "interior": pixels whose eight neighbours are on the pipe too (twin::LabelPixelCounts);
  // fewer than 30 and the pipe is all silhouette, its returns mixed with what lies behind.
  say(o, "    %-22s %9s %8s %9s %9s %9s %9s\n", "object", "true cm", "interior", "found cm",
      "quadric", "err mm", "axis deg");
  json pipes = json::array();
  for (const auto& m : eval.cylinders) {
    if (!m.visible) continue;
    json row = {{"object", m.truth_name},
                {"role", scenes::toString(m.role)},
                {"true_radius_m", m.true_radius_m},
                {"visible_pixels", m.visible_pixels},
                {"interior_pixels", m.interior_pixels},
                {"measurable", m.measurable}};
    if (m.primitive >= 0) {
      say(o, "    %-22s %9.2f %8d %9.2f %9.2f %+9.1f %9.2f\n", m.truth_name.c_str(),
          100 * m.true_radius_m, m.interior_pixels, 100 * m.radius_m, 100 * m.radius_quadric_m,
          1000 * m.radius_error_m, m.axis_angle_error_rad * 180 / M_PI);
      row["primitive"] = m.primitive_id;
      row["radius_m"] = m.radius_m;
      row["radius_quadric_m"] = m.radius_quadric_m;
      row["radius_error_m"] = m.radius_error_m;
      row["axis_angle_error_deg"] = m.axis_angle_error_rad * 180 / M_PI;
      row["axis_offset_m"] = m.axis_offset_m;
    } else {
      say(o, "    %-22s %9.2f %8d %9s\n", m.truth_name.c_str(), 100 * m.true_radius_m,
          m.interior_pixels, "missed");
    }
    pipes.push_back(row);
  }
  say(o, "    found %d of %d visible cylinders (%d of %d measurable); %zu false cylinders\n",
      eval.true_cylinders_found, eval.true_cylinders_visible, eval.true_cylinders_measurable_found,
      eval.true_cylinders_measurable, eval.false_cylinders.size());
  report["cylinders"] = pipes;
  report["cylinders_found"] = eval.true_cylinders_found;
  report["cylinders_visible"] = eval.true_cylinders_visible;
  report["cylinders_measurable"] = eval.true_cylinders_measurable;
  report["cylinders_measurable_found"] = eval.true_cylinders_measurable_found;
  report["false_cylinders"] = eval.false_cylinders.size();

  // 6. Collision world, robot placement, plan, truth check.
  // Returns the model does not explain are obstacles too: what the sensor saw is never free.
  const modeling::UnexplainedPointsParams unexplained_params;
  const std::vector<Eigen::Vector3d> unexplained =
      modeling::unexplainedPoints(model, unexplained_params);
  twin::CollisionWorld collision =
      twin::buildCollisionWorld(world, {}, unexplained, unexplained_params.voxel_m);
  say(o, "  twin:   FCL world of %zu obstacles (%zu unexplained scan returns as %.0f cm spheres)\n",
      collision.size(), unexplained.size(), 100 * unexplained_params.voxel_m);
  report["unexplained_points"] = unexplained.size();
  // What the scan did not see is not free: hidden behind what it hit, outside its view. The
  // averaged frames, not the smoothed image: smoothing drops the mixed pixels along every
  // silhouette, and their rays did pass that far.
  std::shared_ptr<const twin::ObservedSpace> observed;
  if (!o.unobserved_is_free) {
    const modeling::RangeImage averaged = modeling::averageFrames(
        scans, modeling::resolveRoi({}, scans.front().width, scans.front().height), {});
    auto space = std::make_shared<twin::ObservedSpace>();
    space->addView(averaged, model.sigma_m);
    observed = std::move(space);
    say(o, "          the arm may only move where the scan saw empty space\n");
  }
  report["observed_space"] = !o.unobserved_is_free;
  const fs::path robot_path =
      o.robot.empty() ? fs::path(sourceDir()) / "robots" / "artisan_arm.urdf" : fs::path(o.robot);
  planning::RobotModel robot = planning::loadRobot(robot_path);
  // The preferred target; the next one where the arm finds no place to stand by it. (Taking,
  // instead, the target the tool gets nearest took the arm among the tanks' 1/4" lines, which
  // the scanner cannot see: 3 of 10 IODOX demos hit one, against 1 of 10 this way; README.)
  Placement placement;
  placement.reason = "the model has no cylinder to approach";
  const std::vector<int> targets = targetCylinders(world);
  for (const int target : targets) {
    placement = placeRobot(robot, collision, observed.get(), world, target, pose.X_WS, o.seed);
    if (placement.ok) break;
  }
  if (placement.ok) robot.setBasePose(placement.X_WB);
  if (!placement.ok && targets.size() > 1) {
    placement.reason += " (for each of the " + std::to_string(targets.size()) + " cylinders)";
  }
  json plan_json;
  if (!placement.ok) {
    say(o, "  plan:   not attempted: %s\n", placement.reason.c_str());
    plan_json = {{"status", "not attempted"}, {"reason", placement.reason}};
  } else {
    planning::PlannerParams planner_params;
    planner_params.timeout_s = o.plan_timeout_s;
    planner_params.seed = static_cast<std::uint32_t>(o.seed);
    planner_params.observed_space = observed;
    t0 = std::chrono::steady_clock::now();
    const planning::PlanResult plan =
        planning::plan(robot, collision, {placement.q_start, placement.q_goal}, planner_params);
    const double t_plan = secondsSince(t0);
    plan_json = {
        {"status", planning::toString(plan.status)},
        {"reason", plan.reason},
        {"planning_time_s", plan.planning_time_s},
        {"goal_tool_to_pipe_m", placement.goal_tool_to_pipe_m},
        {"target", world.primitives[static_cast<std::size_t>(placement.target)].primitive.id}};
    if (!plan.solved()) {
      say(o, "  plan:   %s: %s  (%.2f s)\n", planning::toString(plan.status).c_str(),
          plan.reason.c_str(), t_plan);
    } else {
      planning::savePath(plan.path, out / "path.json");
      say(o, "  plan:   %s, %zu waypoints, %.2f rad, tool ends %.3f m from %s  (%.2f s) -> %s\n",
          planning::toString(plan.status).c_str(), plan.path.waypoints.size(), plan.path_length_rad,
          placement.goal_tool_to_pipe_m,
          world.primitives[static_cast<std::size_t>(placement.target)].primitive.id.c_str(), t_plan,
          (out / "path.json").c_str());
      t0 = std::chrono::steady_clock::now();
      const planning::TruthCheckResult check =
          planning::checkPathAgainstTruth(robot, scene, plan.path, {});
      say(o,
          "  check:  against the ground truth: %s, minimum clearance %.3f m (%s to %s)  (%.2f s)\n",
          check.collision_free() ? "collision-free" : "COLLIDES", check.min_clearance_m,
          check.link.c_str(), check.object.c_str(), secondsSince(t0));
      plan_json["waypoints"] = plan.path.waypoints.size();
      plan_json["path_length_rad"] = plan.path_length_rad;
      plan_json["truth_min_clearance_m"] = check.min_clearance_m;
      plan_json["truth_collision_free"] = check.collision_free();
      plan_json["truth_nearest_object"] = check.object;
      plan_json["truth_nearest_link"] = check.link;
    }
  }
  report["plan"] = plan_json;
  report["scene"] = scene.name;
  report["frames"] = o.frames;
  report["sigma_m"] = scanner_params.noise.range_sigma_m;
  report["planes"] = planes;
  report["cylinder_primitives"] = cylinders;
  report["timings_s"] = {{"scan", t_scan}, {"model", t_model}, {"total", secondsSince(t_start)}};
  report["output_dir"] = out.string();
  writeFileAtomically(out / "report.json", report.dump(2) + "\n");
  guard.commit();
  if (o.json_output) {
    std::printf("%s\n", report.dump(2).c_str());
  } else {
    say(o, "  outputs in %s (report.json has these numbers)  total %.1f s\n", out.c_str(),
        secondsSince(t_start));
  }
}

void addDemoCommand(CLI::App& app) {
  auto o = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "demo", "Run the whole chain on a bundled scene: scan, model, export, plan, check");
  cmd->add_option("-o,--output", o->out_dir, "Folder for every output")->capture_default_str();
  cmd->add_option("--scene", o->scene, "Bundled scene name or scene file")->capture_default_str();
  cmd->add_option("--view", o->view, "Named sensor pose of the scene (default: its first)");
  cmd->add_option("--frames", o->frames, "Frames to average (2 Hz sequence from one pose)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "Random seed (noise, planner, goal sampling)")
      ->capture_default_str();
  cmd->add_option("--noise", o->noise_sigma_m, "Range noise sigma, metres (default: scanner's)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--robot", o->robot, "Robot URDF (default: robots/artisan_arm.urdf)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--plan-timeout", o->plan_timeout_s, "Planner time budget, seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--unobserved-is-free", o->unobserved_is_free,
                "Let the arm move through space the scan never saw (hidden or outside its view) "
                "where the model has nothing; by default it stays where the scan saw empty space");
  cmd->add_flag("--json", o->json_output, "Print the report as JSON");
  cmd->callback([o] { runDemo(*o); });
}

}  // namespace

ARTISAN_REGISTER_COMMAND(90, addDemoCommand);

}  // namespace artisan::cli
