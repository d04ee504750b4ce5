/// `artisan scenes list|show|generate`: the bundled ground-truth scenes, one scene's contents
/// (objects with role, shape and parameters; sensor poses), and IODOX-like cells generated from
/// parameters and a seed.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "artisan/common/error.h"
#include "artisan/scenes/iodox.h"
#include "artisan/scenes/scene_file.h"
#include "command.h"

namespace artisan::cli {
namespace {

/// A shape's parameters by name, SI units (metres, radians).
nlohmann::json shapeParameters(const scenes::Shape& shape) {
  using namespace scenes;
  return std::visit(
      [](const auto& s) -> nlohmann::json {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, PlanePatch>)
          return {{"size_m", {2 * s.half_size_m.x(), 2 * s.half_size_m.y()}}};
        if constexpr (std::is_same_v<T, Box>)
          return {
              {"size_m", {2 * s.half_size_m.x(), 2 * s.half_size_m.y(), 2 * s.half_size_m.z()}}};
        if constexpr (std::is_same_v<T, Cylinder>)
          return {{"radius_m", s.radius_m}, {"length_m", s.length_m}, {"capped", s.capped}};
        if constexpr (std::is_same_v<T, Sphere>) return {{"radius_m", s.radius_m}};
        if constexpr (std::is_same_v<T, Cone>)
          return {{"radius_bottom_m", s.radius_bottom_m},
                  {"radius_top_m", s.radius_top_m},
                  {"length_m", s.length_m}};
        if constexpr (std::is_same_v<T, TorusSegment>)
          return {{"major_radius_m", s.major_radius_m},
                  {"minor_radius_m", s.minor_radius_m},
                  {"sweep_rad", s.sweep_rad}};
        if constexpr (std::is_same_v<T, TriangleMesh>)
          return {{"path", s.path},
                  {"vertices", s.vertices_O.size()},
                  {"triangles", s.triangles.size()}};
      },
      shape);
}

nlohmann::json poseJson(const Eigen::Isometry3d& X) {
  const Eigen::Vector3d t = X.translation();
  const Eigen::Vector3d rpy = scenes::rpyFromRotation(X.linear());
  return {{"xyz", {t.x(), t.y(), t.z()}}, {"rpy", {rpy.x(), rpy.y(), rpy.z()}}};
}

std::string compact(const nlohmann::json& j) {
  std::string out;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!out.empty()) out += " ";
    out += it.key() + "=" + it.value().dump();
  }
  return out;
}

struct ListOptions {
  bool json_output = false;
};

void runList(const ListOptions& o) {
  const auto bundled = scenes::bundledScenes(sourceDir());
  nlohmann::json out = nlohmann::json::array();
  for (const auto& b : bundled) {
    const scenes::Scene scene = scenes::loadScene(b.path);
    if (o.json_output) {
      out.push_back({{"name", b.name},
                     {"path", b.path.string()},
                     {"objects", scene.objects.size()},
                     {"sensor_poses", scene.sensor_poses.size()},
                     {"description", scene.description}});
    } else {
      std::printf("%-24s %4zu objects  %zu poses  %s\n", b.name.c_str(), scene.objects.size(),
                  scene.sensor_poses.size(), b.path.string().c_str());
    }
  }
  if (o.json_output) std::printf("%s\n", out.dump(2).c_str());
}

struct ShowOptions {
  std::string scene;
  bool json_output = false;
};

void runShow(const ShowOptions& o) {
  const std::filesystem::path file = scenes::resolveScene(o.scene, sourceDir());
  const scenes::Scene scene = scenes::loadScene(file);
  if (o.json_output) {
    nlohmann::json objects = nlohmann::json::array();
    for (const auto& ob : scene.objects) {
      objects.push_back({{"name", ob.name},
                         {"group", ob.group},
                         {"role", scenes::toString(ob.role)},
                         {"shape", scenes::shapeTypeName(ob.shape)},
                         {"parameters", shapeParameters(ob.shape)},
                         {"albedo", ob.material.albedo},
                         {"pose", poseJson(ob.X_WO)}});
    }
    nlohmann::json poses = nlohmann::json::array();
    for (const auto& p : scene.sensor_poses)
      poses.push_back({{"name", p.name}, {"pose", poseJson(p.X_WS)}});
    const nlohmann::json out{{"name", scene.name},
                             {"file", file.string()},
                             {"description", scene.description},
                             {"objects", objects},
                             {"sensor_poses", poses}};
    std::printf("%s\n", out.dump(2).c_str());
    return;
  }
  std::printf("scene %s (%s)\n%s\n", scene.name.c_str(), file.string().c_str(),
              scene.description.c_str());
  std::printf("sensor poses (the first is the default):\n");
  for (const auto& p : scene.sensor_poses) {
    const Eigen::Vector3d t = p.X_WS.translation();
    const Eigen::Vector3d x = p.X_WS.linear().col(0);
    std::printf("  %-16s at [%.3f, %.3f, %.3f] m, looking along [%.3f, %.3f, %.3f]\n",
                p.name.c_str(), t.x(), t.y(), t.z(), x.x(), x.y(), x.z());
  }
  std::printf("objects (%zu):\n", scene.objects.size());
  for (const auto& ob : scene.objects) {
    const Eigen::Vector3d t = ob.X_WO.translation();
    std::printf("  %-28s %-11s %-13s %s  at [%.3f, %.3f, %.3f]%s%s\n", ob.name.c_str(),
                scenes::toString(ob.role).c_str(), scenes::shapeTypeName(ob.shape).c_str(),
                compact(shapeParameters(ob.shape)).c_str(), t.x(), t.y(), t.z(),
                ob.group.empty() ? "" : "  in ", ob.group.c_str());
  }
}

struct GenerateOptions {
  scenes::IodoxParams params;
  std::string output;
  bool json_output = false;
};

void runGenerate(const GenerateOptions& o) {
  const scenes::Scene scene = scenes::generateIodox(o.params);
  scenes::saveScene(scene, o.output);
  if (o.json_output) {
    const nlohmann::json out{{"file", o.output},
                             {"seed", o.params.seed},
                             {"objects", scene.objects.size()},
                             {"sensor_poses", scene.sensor_poses.size()},
                             {"description", scene.description}};
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("wrote %s: %zu objects, %zu sensor poses\n%s\n", o.output.c_str(),
                scene.objects.size(), scene.sensor_poses.size(), scene.description.c_str());
  }
}

void addScenesCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "scenes", "Ground-truth scenes: list the bundled ones, show one, generate an IODOX cell");
  cmd->require_subcommand(1);

  auto list = std::make_shared<ListOptions>();
  CLI::App* list_cmd = cmd->add_subcommand("list", "List the bundled scenes");
  list_cmd->add_flag("--json", list->json_output, "Print the list as JSON");
  list_cmd->callback([list] { runList(*list); });

  auto show = std::make_shared<ShowOptions>();
  CLI::App* show_cmd =
      cmd->add_subcommand("show", "Print a scene's objects (role, shape, parameters) and poses");
  show_cmd->add_option("scene", show->scene, "Bundled scene name (iodox, testbed, ...) or file")
      ->required();
  show_cmd->add_flag("--json", show->json_output, "Print the scene as JSON");
  show_cmd->callback([show] { runShow(*show); });

  auto gen = std::make_shared<GenerateOptions>();
  CLI::App* gen_cmd = cmd->add_subcommand(
      "generate", "Generate an IODOX-like process cell and write it as a scene file");
  gen_cmd->add_option("--seed", gen->params.seed, "Seed (sizes, routing order, layout turn)")
      ->capture_default_str();
  gen_cmd->add_option("--stories", gen->params.stories, "Number of stories, [2, 4]")
      ->capture_default_str();
  gen_cmd->add_option("--story-height", gen->params.story_height_m, "Story height, m")
      ->capture_default_str();
  gen_cmd->add_option("--width", gen->params.width_x_m, "Column spacing in x, m")
      ->capture_default_str();
  gen_cmd->add_option("--depth", gen->params.depth_y_m, "Column spacing in y, m")
      ->capture_default_str();
  gen_cmd
      ->add_option("--grating-pitch", gen->params.grating_pitch_m, "Grating bearing bar spacing, m")
      ->capture_default_str();
  gen_cmd
      ->add_option("--pipe-clearance", gen->params.pipe_clearance_m,
                   "Minimum gap between routed pipes and everything else, m")
      ->capture_default_str();
  gen_cmd->add_option("-o,--output", gen->output, "Scene file to write (YAML)")->required();
  gen_cmd->add_flag("--json", gen->json_output, "Print a summary as JSON");
  gen_cmd->callback([gen] { runGenerate(*gen); });
}

}  // namespace

ARTISAN_REGISTER_COMMAND(10, addScenesCommand);

}  // namespace artisan::cli
