/// `artisan render [world.json] [--truth SCENE | --scene SCENE] [--robot R --path path.json]
/// [--camera x,y,z --target x,y,z] [--width W --height H] -o view.png`: offscreen pictures
/// (OSMesa, no display needed) of a world model, a ground-truth scene, and a planned path.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <string>

#include "artisan/common/error.h"
#include "artisan/planning/path_io.h"
#include "artisan/planning/robot_model.h"
#include "artisan/scenes/scene_file.h"
#include "artisan/twin/render.h"
#include "artisan/twin/world_model.h"
#include "cli_util.h"
#include "command.h"

namespace artisan::cli {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

struct RenderOptions {
  std::string world;
  std::string truth;
  std::string scene;
  std::string truth_mode = "overlay";
  double truth_opacity = 0.35;
  std::string robot;
  std::string path;
  int samples_per_segment = 8;
  std::string camera, target;
  double fov_deg = 45.0;
  double azimuth_deg = -55.0;
  double elevation_deg = 28.0;
  int width_px = 1024;
  int height_px = 768;
  int supersampling = 2;
  std::string background;
  bool accepted_only = false;
  bool show_rejected = false;
  bool show_sensors = false;
  std::string output;
  bool json_output = false;
};

Eigen::Vector3d toVector3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

/// Each sensor pose as a small box (the scanner head) and a thin capsule along its boresight.
void addSensorMarkers(twin::ViewContent& view, const scenes::Scene& scene) {
  std::vector<twin::Solid> heads;
  std::vector<twin::Capsule> boresights;
  for (const scenes::SensorPose& pose : scene.sensor_poses) {
    twin::Solid head;
    head.id = pose.name;
    head.X_WG = pose.X_WS;
    head.box_size_m = {0.16, 0.12, 0.12};
    heads.push_back(head);
    const Eigen::Vector3d p_WS = pose.X_WS.translation();
    boresights.push_back({p_WS, p_WS + 0.6 * pose.X_WS.linear().col(0), 0.012});
  }
  twin::addSolids(view, heads, {0.75, 0.1, 0.1});
  twin::addCapsules(view, boresights, {0.75, 0.1, 0.1});
}

/// The robot at every waypoint of the path (as its enclosing capsules) and its last link's
/// origin sampled along the straight joint-space segments between waypoints.
void addPath(twin::ViewContent& view, const RenderOptions& o) {
  const planning::Path path = planning::loadPath(o.path);
  planning::RobotModel robot = planning::loadRobot(planning::resolveRobot(o.robot, sourceDir()));
  ARTISAN_THROW_UNLESS(path.joint_names == robot.jointNames(), o.path, ": joints of the path (",
                       path.joint_names.size(), ") are not those of robot ", robot.name(), " (",
                       robot.dof(), ")");
  robot.setBasePose(path.X_WB);
  std::vector<std::vector<twin::Capsule>> capsules_W;
  for (const Eigen::VectorXd& q : path.waypoints) {
    capsules_W.push_back(robot.posedCapsules(q).capsules_W);
  }
  std::vector<Eigen::Vector3d> p_W_tool;
  for (std::size_t k = 0; k < path.waypoints.size(); ++k) {
    const int samples = k + 1 < path.waypoints.size() ? o.samples_per_segment : 1;
    for (int s = 0; s < samples; ++s) {
      const double t = static_cast<double>(s) / o.samples_per_segment;
      const Eigen::VectorXd q =
          k + 1 < path.waypoints.size()
              ? Eigen::VectorXd(path.waypoints[k] + t * (path.waypoints[k + 1] - path.waypoints[k]))
              : path.waypoints[k];
      p_W_tool.push_back(robot.linkPoses(q).back().translation());
    }
  }
  if (p_W_tool.size() < 2) p_W_tool.clear();
  twin::addRobotPath(view, capsules_W, p_W_tool);
}

void runRender(const RenderOptions& o) {
  ARTISAN_THROW_UNLESS(o.world.empty() != o.scene.empty(),
                       "render: give either a world model file or --scene SCENE (not both)");
  ARTISAN_THROW_UNLESS(o.truth.empty() || !o.world.empty(),
                       "render: --truth overlays a scene on a world model; use --scene alone");
  ARTISAN_THROW_UNLESS(o.robot.empty() == o.path.empty(), "render: --robot and --path go together");
  ARTISAN_THROW_UNLESS(o.truth_mode == "overlay" || o.truth_mode == "side-by-side",
                       "render: --truth-mode must be overlay or side-by-side, got ", o.truth_mode);
  ARTISAN_THROW_UNLESS(o.target.empty() || !o.camera.empty(), "render: --target needs --camera");

  twin::ViewContent main_view;   // world model (or the scene alone), robot, path
  twin::ViewContent truth_view;  // side-by-side panel
  std::size_t primitives = 0, objects = 0;
  std::optional<scenes::Scene> shown_scene;
  if (!o.world.empty()) {
    const twin::WorldModel world = twin::loadWorld(o.world);
    primitives = world.primitives.size();
    twin::WorldStyle style;
    style.solids.include_candidates = !o.accepted_only;
    style.show_rejected = o.show_rejected;
    twin::addWorld(main_view, world, style);
  }
  const std::string scene_name = !o.scene.empty() ? o.scene : o.truth;
  if (!scene_name.empty()) {
    shown_scene = scenes::loadScene(scenes::resolveScene(scene_name, sourceDir()));
    objects = shown_scene->objects.size();
    if (!o.scene.empty()) {
      twin::addScene(main_view, *shown_scene);
      if (o.show_sensors) addSensorMarkers(main_view, *shown_scene);
    } else if (o.truth_mode == "overlay") {
      twin::addScene(main_view, *shown_scene, o.truth_opacity);
    } else {
      twin::addScene(truth_view, *shown_scene);
      if (o.show_sensors) addSensorMarkers(truth_view, *shown_scene);
    }
  }
  if (!o.path.empty()) addPath(main_view, o);

  const bool side_by_side = !o.truth.empty() && o.truth_mode == "side-by-side";
  twin::RenderParams params;
  params.width_px = side_by_side ? o.width_px / 2 : o.width_px;
  params.height_px = o.height_px;
  params.supersampling = o.supersampling;
  if (!o.background.empty()) {
    params.background_rgb = toVector3(parseNumberList(o.background, 3, "--background"));
  }
  twin::Camera camera;
  camera.vertical_fov_rad = o.fov_deg * kDegToRad;
  Eigen::AlignedBox3d bounds = main_view.bounds_W();
  bounds.extend(truth_view.bounds_W());
  if (!o.camera.empty()) {
    camera.p_W_eye = toVector3(parseNumberList(o.camera, 3, "--camera"));
    ARTISAN_THROW_UNLESS(!o.target.empty() || !bounds.isEmpty(),
                         "render: nothing to look at; give --target");
    camera.p_W_target =
        !o.target.empty() ? toVector3(parseNumberList(o.target, 3, "--target")) : bounds.center();
  } else {
    ARTISAN_THROW_UNLESS(!bounds.isEmpty(), "render: nothing to draw (no solids or objects)");
    twin::ViewDirection direction;
    direction.azimuth_rad = o.azimuth_deg * kDegToRad;
    direction.elevation_rad = o.elevation_deg * kDegToRad;
    std::vector<Eigen::Vector3d> points_W = main_view.points_W();
    const std::vector<Eigen::Vector3d> truth_points_W = truth_view.points_W();
    points_W.insert(points_W.end(), truth_points_W.begin(), truth_points_W.end());
    camera = twin::framingCamera(points_W, static_cast<double>(params.width_px) / params.height_px,
                                 camera.vertical_fov_rad, direction);
  }
  params.camera = camera;
  twin::RgbImage image = twin::render(main_view, params);
  if (side_by_side) image = twin::sideBySide(image, twin::render(truth_view, params));
  twin::writePng(image, o.output);

  if (o.json_output) {
    const nlohmann::json out = {
        {"output", o.output},
        {"width_px", image.width_px},
        {"height_px", image.height_px},
        {"primitives", primitives},
        {"scene_objects", objects},
        {"camera",
         {{"eye", {camera.p_W_eye.x(), camera.p_W_eye.y(), camera.p_W_eye.z()}},
          {"target", {camera.p_W_target.x(), camera.p_W_target.y(), camera.p_W_target.z()}},
          {"vertical_fov_deg", camera.vertical_fov_rad / kDegToRad}}}};
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("wrote %s (%d x %d; camera at %.2f,%.2f,%.2f looking at %.2f,%.2f,%.2f)\n",
                o.output.c_str(), image.width_px, image.height_px, camera.p_W_eye.x(),
                camera.p_W_eye.y(), camera.p_W_eye.z(), camera.p_W_target.x(),
                camera.p_W_target.y(), camera.p_W_target.z());
  }
}

void addRenderCommand(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render a picture (PNG) of a world model, a ground-truth scene, and a planned path.\n"
      "Offscreen software OpenGL (OSMesa): no display needed.\n"
      "  artisan render world.json --truth iodox -o view.png\n"
      "  artisan render --scene testbed -o testbed.png\n"
      "  artisan render world.json --robot arm --path path.json -o path.png");
  cmd->add_option("world", o->world, "World model JSON (from `artisan model`)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--scene", o->scene,
                  "Render this ground-truth scene alone (a bundled name or a scene file)");
  cmd->add_option("--truth", o->truth,
                  "Also show this ground-truth scene with the world model (see --truth-mode)");
  cmd->add_option("--truth-mode", o->truth_mode,
                  "overlay: scene drawn semi-transparent over the model; side-by-side: model "
                  "left, scene right, each half the width")
      ->capture_default_str();
  cmd->add_option("--truth-opacity", o->truth_opacity, "Opacity of the overlaid scene, (0, 1]")
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
  cmd->add_option("--robot", o->robot,
                  "Robot URDF file or bundled robot (arm, planar3), drawn along --path");
  cmd->add_option("--path", o->path, "Path JSON (from `artisan plan`): robot at every waypoint")
      ->check(CLI::ExistingFile);
  cmd->add_option("--trace-samples", o->samples_per_segment, "Tool-trace samples per path segment")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--camera", o->camera,
                  "Camera position x,y,z (m); default: a 3/4 view "
                  "framing everything drawn");
  cmd->add_option("--target", o->target,
                  "Point the camera looks at x,y,z (m); default: the "
                  "centre of what is drawn");
  cmd->add_option("--fov", o->fov_deg, "Vertical field of view, degrees")
      ->check(CLI::Range(1.0, 170.0))
      ->capture_default_str();
  cmd->add_option("--azimuth", o->azimuth_deg,
                  "Default camera: azimuth of the eye about +z from +x, degrees")
      ->capture_default_str();
  cmd->add_option("--elevation", o->elevation_deg,
                  "Default camera: elevation of the eye above the target, degrees")
      ->check(CLI::Range(-89.0, 89.0))
      ->capture_default_str();
  cmd->add_option("--width", o->width_px, "Picture width, pixels")
      ->check(CLI::Range(2, 8192))
      ->capture_default_str();
  cmd->add_option("--height", o->height_px, "Picture height, pixels")
      ->check(CLI::Range(1, 8192))
      ->capture_default_str();
  cmd->add_option("--supersampling", o->supersampling,
                  "Anti-aliasing: render N times larger each way and average")
      ->check(CLI::Range(1, 4))
      ->capture_default_str();
  cmd->add_option("--background", o->background, "Background colour r,g,b in [0, 1]");
  cmd->add_flag("--accepted-only", o->accepted_only,
                "Draw only accepted primitives (default: candidates too)");
  cmd->add_flag("--show-rejected", o->show_rejected, "Also draw rejected primitives, in red");
  cmd->add_flag("--show-sensors", o->show_sensors,
                "Mark the scene's sensor poses (box and boresight)");
  cmd->add_option("-o,--output", o->output, "Output PNG file")->required();
  cmd->add_flag("--json", o->json_output, "Print the result (camera, size) as JSON");
  cmd->callback([o] { runRender(*o); });
}

}  // namespace

ARTISAN_REGISTER_COMMAND(70, addRenderCommand);

}  // namespace artisan::cli
