/// `artisan export world.json --urdf F --sdf F --mjcf F --mesh F`: exports for simulators.
#include <cstdio>

#include "artisan/common/error.h"
#include "artisan/twin/export.h"
#include "artisan/twin/world_model.h"
#include "cli_util.h"
#include "command.h"

namespace artisan::cli {
namespace {

struct ExportOptions {
  std::string world;
  std::string urdf, sdf, mjcf, mesh;
  double plane_thickness_m = 0.02;
  double inflation_m = 0.0;
  bool accepted_only = false;
};

void runExport(const ExportOptions& o) {
  ARTISAN_THROW_UNLESS(!o.urdf.empty() || !o.sdf.empty() || !o.mjcf.empty() || !o.mesh.empty(),
                       "export: give at least one of --urdf, --sdf, --mjcf, --mesh");
  const twin::WorldModel world = twin::loadWorld(o.world);
  twin::ExportParams params;
  params.solids.plane_thickness_m = o.plane_thickness_m;
  params.solids.inflation_m = o.inflation_m;
  params.solids.include_candidates = !o.accepted_only;
  const std::size_t solids = twin::worldSolids(world, params.solids).size();
  OutputGuard guard;  // one export failing removes the others written by this run
  for (const std::string* path : {&o.urdf, &o.sdf, &o.mjcf, &o.mesh})
    if (!path->empty()) guard.file(*path);
  if (!o.urdf.empty()) twin::exportUrdf(world, o.urdf, params);
  if (!o.sdf.empty()) twin::exportSdf(world, o.sdf, params);
  if (!o.mjcf.empty()) twin::exportMjcf(world, o.mjcf, params);
  if (!o.mesh.empty()) twin::exportMesh(world, o.mesh, params);
  guard.commit();
  for (const std::string* f : {&o.urdf, &o.sdf, &o.mjcf, &o.mesh}) {
    if (!f->empty()) std::printf("wrote %s (%zu solids)\n", f->c_str(), solids);
  }
}

void addExportCommand(CLI::App& app) {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Export a world model for simulators: URDF, SDF, MJCF, or a mesh (assimp)");
  cmd->add_option("world", options->world, "World model JSON (from `artisan model`)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--urdf", options->urdf, "Write a URDF (one fixed link per primitive)");
  cmd->add_option("--sdf", options->sdf, "Write an SDF 1.6 static model");
  cmd->add_option("--mjcf", options->mjcf, "Write a MuJoCo MJCF worldbody");
  cmd->add_option("--mesh", options->mesh,
                  "Write a triangle mesh; format from the extension: .obj .stl .ply .gltf .glb");
  cmd->add_option("--plane-thickness", options->plane_thickness_m,
                  "Thickness of the slab given to each plane, metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--inflate", options->inflation_m, "Safety margin added to every solid, metres")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--accepted-only", options->accepted_only,
                "Export only primitives whose status is accepted (default: candidates too)");
  cmd->callback([options] { runExport(*options); });
}

}  // namespace

ARTISAN_REGISTER_COMMAND(40, addExportCommand);

}  // namespace artisan::cli
