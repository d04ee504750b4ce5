/// `artisan model SCAN.pcd... [--roi r0,c0,r1,c1] [--debug-dir D] [--json] -o world.json`:
/// reconstructs planes and cylinders from frames of one pose (the paper's modeling chain).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <variant>
#include <vector>

#include "artisan/common/error.h"
#include "artisan/common/pcd_io.h"
#include "artisan/common/pgm.h"
#include "artisan/common/ply_io.h"
#include "artisan/common/png.h"
#include "artisan/modeling/reconstruct.h"
#include "artisan/modeling/unexplained.h"
#include "artisan/twin/world_model.h"
#include "cli_util.h"
#include "command.h"
#include "model_views.h"

namespace artisan::cli {
namespace {

struct ModelOptions {
  std::vector<std::string> scans;
  std::string roi;
  std::string debug_dir;
  std::string segmentation;        ///< 16-bit PGM of the model's region labels (label + 1)
  std::string unexplained_points;  ///< PLY of the returns no primitive explains
  std::string output;
  bool json = false;
  bool timings = false;
  bool refine_poses = false;
  bool no_tori = false;
  bool no_bent_cylinders = false;
  bool no_plane_merge = false;
  bool no_cones = false;
  bool region_split = false;
  bool merge_backoff = false;
  bool strip_joins = false;
  bool plane_along_rays = false;
  bool corner_along_rays = false;
  bool trimmed_refit = false;  ///< accepted, the default
  bool no_trimmed_refit = false;
  double sigma_m = 0.0;
};

std::string describe(const modeling::Primitive& p) {
  char buf[256];
  if (const auto* c = std::get_if<modeling::CylinderPrimitive>(&p.shape)) {
    std::snprintf(buf, sizeof buf, "r %.4f m (quadric %.4f)  axis (%.3f %.3f %.3f)  len %.3f m",
                  c->radius_m, c->radius_quadric_m, c->axis_direction_F.x(),
                  c->axis_direction_F.y(), c->axis_direction_F.z(),
                  c->extent_max_m - c->extent_min_m);
  } else if (const auto* pl = std::get_if<modeling::PlanePrimitive>(&p.shape)) {
    std::snprintf(buf, sizeof buf, "n (%.3f %.3f %.3f)  d %.4f m", pl->normal_F.x(),
                  pl->normal_F.y(), pl->normal_F.z(), pl->offset_m);
  } else if (const auto* sp = std::get_if<modeling::SpherePrimitive>(&p.shape)) {
    std::snprintf(buf, sizeof buf, "sphere r %.4f m  centre (%.3f %.3f %.3f)", sp->radius_m,
                  sp->center_F.x(), sp->center_F.y(), sp->center_F.z());
  } else if (const auto* b = std::get_if<modeling::BoxPrimitive>(&p.shape)) {
    const Eigen::Vector3d c = b->X_FB.translation();
    std::snprintf(buf, sizeof buf, "box %.3f x %.3f x %.3f m  centre (%.3f %.3f %.3f)  %zu faces",
                  b->size_m.x(), b->size_m.y(), b->size_m.z(), c.x(), c.y(), c.z(),
                  b->face_ids.size());
  } else if (const auto* t = std::get_if<modeling::TorusSegmentPrimitive>(&p.shape)) {
    const Eigen::Vector3d c = t->X_FT.translation();
    std::snprintf(
        buf, sizeof buf, "torus r %.4f m  R %.3f m  sweep %.1f deg  centre (%.3f %.3f %.3f)%s%s%s",
        t->minor_radius_m, t->major_radius_m, t->sweep_rad * 180.0 / M_PI, c.x(), c.y(), c.z(),
        t->joins.empty() ? "" : "  joins ", t->joins.empty() ? "" : t->joins.front().c_str(),
        t->joins.size() < 2 ? "" : (" " + t->joins[1]).c_str());
  } else if (const auto* cn = std::get_if<modeling::ConePrimitive>(&p.shape)) {
    std::snprintf(buf, sizeof buf, "cone r %.4f -> %.4f m  axis (%.3f %.3f %.3f)  len %.3f m",
                  cn->radius_min_end_m, cn->radius_max_end_m, cn->axis_direction_F.x(),
                  cn->axis_direction_F.y(), cn->axis_direction_F.z(),
                  cn->extent_max_m - cn->extent_min_m);
  } else {
    std::snprintf(buf, sizeof buf, "unclassified quadric");
  }
  return buf;
}

void runModel(const ModelOptions& o) {
  std::vector<OrganizedScan> frames;
  frames.reserve(o.scans.size());
  for (const std::string& path : o.scans) frames.push_back(readPcd(path));
  modeling::ReconstructionParams params;
  params.extraction.cone.enabled = !o.no_cones;
  params.region_split.enabled = o.region_split;
  params.merge_backoff.enabled = o.merge_backoff;
  params.strip_joins.enabled = o.strip_joins;
  params.extraction.plane_residuals_along_rays = o.plane_along_rays;
  params.extraction.corner_residuals_along_rays = o.corner_along_rays;
  ARTISAN_THROW_UNLESS(!(o.trimmed_refit && o.no_trimmed_refit),
                       "--trimmed-refit and --no-trimmed-refit contradict each other");
  params.extraction.trimmed_refit = !o.no_trimmed_refit;
  if (!o.roi.empty()) {
    const std::vector<double> v = parseNumberList(o.roi, 4, "--roi");
    for (double x : v) {
      ARTISAN_THROW_UNLESS(x == std::floor(x), "--roi: pixel indices must be integers, got ", x);
      ARTISAN_THROW_UNLESS(std::abs(x) <= 1e6, "--roi: pixel index ", x, " is out of range");
    }
    params.roi.row_begin = static_cast<int>(v[0]);
    params.roi.col_begin = static_cast<int>(v[1]);
    params.roi.row_end = static_cast<int>(v[2]);
    params.roi.col_end = static_cast<int>(v[3]);
  }
  params.sigma_m = o.sigma_m;
  params.torus.enabled = !o.no_tori;
  params.torus.replace_bent_cylinders = !o.no_bent_cylinders;
  params.merge_coplanar_planes = !o.no_plane_merge;
  // Frames from several sensor poses are several views: each pose's frames are averaged and
  // modelled, then the views are fused into one world model (modeling/fusion.h).
  OutputGuard guard;  // a failure half-way (or Ctrl-C, --time-limit) leaves no partial outputs
  guard.file(o.output);
  if (!o.segmentation.empty()) guard.file(o.segmentation);
  if (!o.debug_dir.empty()) guard.directory(o.debug_dir);
  if (!o.unexplained_points.empty()) guard.file(o.unexplained_points);
  if (groupByViewpoint(frames).size() > 1) {
    ARTISAN_THROW_UNLESS(
        o.segmentation.empty() && o.debug_dir.empty() && o.unexplained_points.empty(),
        "--segmentation, --debug-dir and --unexplained-points need frames of one pose (got "
        "several viewpoints)");
    MultiViewSummary summary;
    twin::WorldModel world = reconstructMultiView(o.scans, params, {}, &summary, o.refine_poses);
    twin::connectPipes(world);
    twin::saveWorld(world, o.output);
    guard.commit();
    if (o.json) {
      nlohmann::json j;
      j["output"] = o.output;
      j["views"] = summary.views;
      j["notes"] = summary.notes;
      const nlohmann::json written = nlohmann::json::parse(twin::worldToJsonString(world));
      j["primitives"] = written["primitives"];
      if (written.contains("joints")) j["joints"] = written["joints"];
      if (written.contains("valves")) j["valves"] = written["valves"];
      j["pipe_runs"] = modeling::pipeRuns(world.joints);
      std::printf("%s\n", j.dump(2).c_str());
      return;
    }
    std::printf("%zu views fused into %zu primitives; wrote %s\n", summary.views,
                world.primitives.size(), o.output.c_str());
    for (const std::string& note : summary.notes) std::printf("  %s\n", note.c_str());
    return;
  }
  if (o.refine_poses)
    std::printf("--refine-poses: all frames share one pose, nothing to register\n");
  const modeling::ModelResult result = modeling::reconstruct(frames, params);

  twin::WorldModel world;
  for (const modeling::Primitive& p : result.primitives) {
    twin::WorldPrimitive wp;
    wp.primitive = p;
    wp.status = twin::Status::kCandidate;
    wp.source_scans = o.scans;
    world.primitives.push_back(std::move(wp));
  }
  twin::connectPipes(world);
  twin::saveWorld(world, o.output);

  if (!o.segmentation.empty()) {
    // Full image size, ROI offset applied: value = the model's region label + 1
    // (ModelResult::segment_labels), 0 = no region.
    const int width = frames.front().width;
    const int height = frames.front().height;
    std::vector<std::uint16_t> values(static_cast<std::size_t>(width) * height, 0);
    for (int r = 0; r < result.roi.rows; ++r) {
      for (int c = 0; c < result.roi.cols; ++c) {
        const int label = result.segment_labels[static_cast<std::size_t>(r) * result.roi.cols + c];
        if (label < 0) continue;
        ARTISAN_THROW_UNLESS(label < 65535, "--segmentation: region label ", label,
                             " does not fit a 16-bit PGM");
        values[static_cast<std::size_t>(result.roi.row0 + r) * width + result.roi.col0 + c] =
            static_cast<std::uint16_t>(label + 1);
      }
    }
    writePgm16(o.segmentation, width, height, values);
  }

  if (!o.debug_dir.empty()) {
    ensureDirectory(o.debug_dir);
    for (const modeling::DebugImage& d : modeling::debugImages(result)) {
      writePngRgb8(std::filesystem::path(o.debug_dir) / (d.name + ".png"), d.image.width,
                   d.image.height, d.image.rgb);
    }
  }

  std::size_t unexplained = 0;
  if (!o.unexplained_points.empty()) {
    const std::vector<Eigen::Vector3d> points = modeling::unexplainedPoints(result);
    writePly(o.unexplained_points, points);
    unexplained = points.size();
  }

  guard.commit();
  if (o.json) {
    nlohmann::json j;
    j["output"] = o.output;
    j["sigma_m"] = result.sigma_m;
    j["mesh_vertices"] = result.mesh_vertices;
    j["planar_regions"] = result.planar_regions;
    j["quadric_regions"] = result.quadric_regions;
    if (!o.unexplained_points.empty()) j["unexplained_points"] = unexplained;
    for (const auto& t : result.timings) {
      j["timings_s"][t.stage] = t.seconds;
      j["cpu_timings_s"][t.stage] = t.cpu_seconds;
    }
    const nlohmann::json written = nlohmann::json::parse(twin::worldToJsonString(world));
    j["primitives"] = written["primitives"];
    if (written.contains("joints")) j["joints"] = written["joints"];
    if (written.contains("valves")) j["valves"] = written["valves"];
    j["pipe_runs"] = modeling::pipeRuns(world.joints);
    if (!result.merge_backoffs.empty()) j["merge_backoff_joins"] = result.merge_backoff_joins;
    for (const auto& b : result.merge_backoffs) {
      j["merge_backoffs"].push_back({{"region", b.region},
                                     {"new_region", b.new_region},
                                     {"kept_points", b.kept_points},
                                     {"split_points", b.split_points},
                                     {"error_reduction_m2", b.error_reduction_m2}});
    }
    for (const auto& s : result.region_splits) {
      j["region_splits"].push_back({{"region", s.region},
                                    {"new_region", s.new_region},
                                    {"cylinder_points", s.cylinder_points},
                                    {"remainder_points", s.remainder_points},
                                    {"radius_m", s.radius_m}});
    }
    for (const auto& s : result.strip_joins) {
      j["strip_joins"].push_back({{"region", s.region},
                                  {"absorbed", s.absorbed},
                                  {"points", s.points},
                                  {"error_increase_sigma2", s.error_increase_sigma2}});
    }
    for (const auto& m : result.split_cylinder_merges) {
      j["split_cylinder_merges"].push_back({{"id", m.kept_id}, {"pieces", m.absorbed_ids}});
    }
    for (const auto& f : result.fragment_absorptions) {
      j["plane_fragments"].push_back({{"plane", f.plane_id},
                                      {"region", f.region},
                                      {"removed_primitive", f.primitive_id},
                                      {"pixels", f.pixels}});
    }
    for (const auto& m : result.coplanar_plane_merges) {
      j["coplanar_plane_merges"].push_back({{"id", m.kept_id},
                                            {"pieces", m.absorbed_ids},
                                            {"gap_rays", m.gap_rays},
                                            {"see_through_rays", m.see_through_rays}});
    }
    for (const auto& r : result.rejected) {
      j["rejected"].push_back({{"region", r.region},
                               {"kind", r.kind},
                               {"reason", r.reason},
                               {"points", r.point_count}});
    }
    for (const auto& m : result.torus_merges) {
      j["torus_merges"].push_back({{"kept", m.kept_id},
                                   {"absorbed", m.absorbed_id},
                                   {"error_increase_sigma2", m.error_increase_sigma2}});
    }
    for (const auto& d : result.bent_cylinders) {
      j["bent_cylinders"].push_back({{"cylinder", d.cylinder_id},
                                     {"torus", d.torus_id},
                                     {"quadric", d.quadric_id},
                                     {"replaced", d.replaced},
                                     {"reason", d.reason},
                                     {"halves_angle_rad", d.halves_angle_rad},
                                     {"halves_sigma_rad", d.halves_sigma_rad},
                                     {"gain", d.gain}});
    }
    for (const auto& d : result.torus_decisions) {
      j["torus_decisions"].push_back({{"a", d.a},
                                      {"b", d.b},
                                      {"ok", d.ok},
                                      {"reason", d.reason},
                                      {"points", d.points},
                                      {"rms_m", d.rms_m},
                                      {"gain_over_cylinders", d.gain_over_cylinders},
                                      {"gain_over_plane", d.gain_over_plane},
                                      {"gain_over_cylinder", d.gain_over_cylinder}});
    }
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf(
      "%zu frame(s), ROI %dx%d at (%d,%d), sigma %.4f m, %zu mesh vertices, %zu planar "
      "and %zu quadric regions\n",
      frames.size(), result.roi.rows, result.roi.cols, result.roi.row0, result.roi.col0,
      result.sigma_m, result.mesh_vertices, result.planar_regions, result.quadric_regions);
  std::printf("%-8s %8s %9s  %s\n", "id", "points", "rms_m", "parameters");
  for (const modeling::Primitive& p : result.primitives) {
    std::printf("%-8s %8zu %9.4f  %s\n", p.id.c_str(), p.point_count, p.fit_rms_m,
                describe(p).c_str());
  }
  double total = 0;
  double total_cpu = 0;
  for (const auto& t : result.timings) {
    total += t.seconds;
    total_cpu += t.cpu_seconds;
  }
  if (o.timings) {
    for (const auto& t : result.timings) {
      std::printf("  %-22s %8.1f ms cpu %8.1f ms wall\n", t.stage.c_str(), t.cpu_seconds * 1e3,
                  t.seconds * 1e3);
    }
  }
  for (const auto& run : modeling::pipeRuns(world.joints)) {
    std::string members;
    for (const std::string& id : run) members += (members.empty() ? "" : ", ") + id;
    std::printf("pipe run: %s\n", members.c_str());
  }
  for (const modeling::PipeJoint& j : world.joints) {
    std::printf("  joint %s %s-%s at (%.3f, %.3f, %.3f) m\n", modeling::toString(j.kind).c_str(),
                j.a.c_str(), j.b.c_str(), j.p_F.x(), j.p_F.y(), j.p_F.z());
  }
  for (const modeling::ValveComposite& v : world.valves) {
    std::string pipes, parts;
    for (const std::string& id : v.pipes) pipes += (pipes.empty() ? "" : ", ") + id;
    for (const std::string& id : v.parts) parts += (parts.empty() ? "" : ", ") + id;
    std::printf("valve: body %s on %s%s at (%.3f, %.3f, %.3f) m\n", v.body.c_str(), pipes.c_str(),
                parts.empty() ? "" : (", parts " + parts).c_str(), v.p_F.x(), v.p_F.y(), v.p_F.z());
  }
  for (const auto& b : result.merge_backoffs) {
    std::printf(
        "region %d: quadric merge undone (union's fit error minus the parts' %+.3g m^2), %zu "
        "points split off as region %d, %zu left\n",
        b.region, b.error_reduction_m2, b.split_points, b.new_region, b.kept_points);
  }
  if (result.merge_backoff_joins > 0) {
    std::printf("%zu pair(s) of those parts joined again into one curved region\n",
                result.merge_backoff_joins);
  }
  for (const auto& s : result.region_splits) {
    std::printf(
        "region %d: a cylinder of %zu points (r %.3f m) split off as region %d, %zu points "
        "left\n",
        s.region, s.cylinder_points, s.radius_m, s.new_region, s.remainder_points);
  }
  for (const auto& s : result.strip_joins) {
    std::string absorbed, et;
    for (std::size_t k = 0; k < s.absorbed.size(); ++k) {
      absorbed += (k == 0 ? "" : " + ") + std::to_string(s.absorbed[k]);
      char buf[32];
      std::snprintf(buf, sizeof buf, "%s%.1f", k == 0 ? "" : ", ", s.error_increase_sigma2[k]);
      et += buf;
    }
    std::printf("region %d: strips of one pipe joined (regions %s; %zu points; E_T %s sigma^2)\n",
                s.region, absorbed.c_str(), s.points, et.c_str());
  }
  for (const auto& m : result.split_cylinder_merges) {
    std::string pieces;
    for (const std::string& id : m.absorbed_ids) pieces += (pieces.empty() ? "" : " + ") + id;
    std::printf("%s: one object split into %zu pieces (%s), merged into one\n", m.kept_id.c_str(),
                m.absorbed_ids.size(), pieces.c_str());
  }
  if (!result.fragment_absorptions.empty()) {
    std::size_t pixels = 0, removed = 0;
    for (const auto& f : result.fragment_absorptions) {
      pixels += f.pixels;
      removed += f.primitive_id.empty() ? 0 : 1;
    }
    std::printf(
        "%zu pixels of %zu neighbouring regions lie on planes and joined them (%zu "
        "fragments' primitives removed)\n",
        pixels, result.fragment_absorptions.size(), removed);
  }
  for (const auto& d : result.bent_cylinders) {
    if (!d.quadric_id.empty()) {
      std::printf("%s: a bend that no torus explains (%s); kept as %s\n", d.cylinder_id.c_str(),
                  d.reason.c_str(), d.quadric_id.c_str());
    }
    if (!d.replaced) continue;
    std::printf(
        "%s: a bend, not a pipe (its halves' axes %.0f deg apart); replaced by %s (gain %.0f)\n",
        d.cylinder_id.c_str(), d.halves_angle_rad * 180.0 / std::numbers::pi, d.torus_id.c_str(),
        d.gain);
  }
  for (const auto& m : result.torus_merges) {
    std::printf("%s: the same elbow as %s, merged into it (chi^2 rise %.1f)\n",
                m.absorbed_id.c_str(), m.kept_id.c_str(), m.error_increase_sigma2);
  }
  for (const auto& m : result.coplanar_plane_merges) {
    std::string pieces;
    for (const std::string& id : m.absorbed_ids) pieces += (pieces.empty() ? "" : " + ") + id;
    std::printf(
        "%s: one surface split into %zu planes (%s), merged into one (%zu of %zu rays "
        "between them see beyond it)\n",
        m.kept_id.c_str(), m.absorbed_ids.size(), pieces.c_str(), m.see_through_rays, m.gap_rays);
  }
  std::printf("%zu rejected candidate(s); %.0f ms (cpu %.0f ms); wrote %s\n",
              result.rejected.size(), total * 1e3, total_cpu * 1e3, o.output.c_str());
  if (!o.unexplained_points.empty()) {
    std::printf("wrote %zu unexplained scan returns to %s\n", unexplained,
                o.unexplained_points.c_str());
  }
}

void addModelCommand(CLI::App& app) {
  auto options = std::make_shared<ModelOptions>();
  CLI::App* cmd = app.add_subcommand("model",
                                     "Reconstruct planes and cylinders from PCD scan frames: "
                                     "frames of one pose are averaged; several poses are fused");
  cmd->add_option("scans", options->scans,
                  "Organized PCD frames (same VIEWPOINT = one sequence; different = views to fuse)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--roi", options->roi,
                  "Region of interest r0,c0,r1,c1: rows [r0,r1), columns [c0,c1); whole image "
                  "by default");
  cmd->add_option("--sigma", options->sigma_m,
                  "Range noise of the averaged image, metres (default: estimated)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--debug-dir", options->debug_dir,
                  "Write a PNG per stage (smoothed range, mesh, planar and quadric regions)");
  cmd->add_option("--segmentation", options->segmentation,
                  "Write the model's region labels as a 16-bit PGM (the quadric regions, with each "
                  "pipe's region grown to the pixels its cylinder explains; label + 1, 0 = "
                  "none; full image size) for artisan eval --segmentation");
  cmd->add_option("--unexplained-points", options->unexplained_points,
                  "Write the scan returns that no primitive explains as a PLY cloud, for "
                  "artisan plan --obstacle-points");
  cmd->add_flag("--json", options->json, "Print the result as JSON");
  cmd->add_flag("--timings", options->timings, "Print the CPU and wall time of each stage");
  cmd->add_flag("--no-plane-merge", options->no_plane_merge,
                "Keep the planes of one surface that something in front cut apart as separate "
                "planes (for comparisons)");
  cmd->add_flag("--no-tori", options->no_tori,
                "Do not look for pipe elbows (torus segments) at the cylinders' ends");
  cmd->add_flag("--no-bent-cylinders", options->no_bent_cylinders,
                "Keep a cylinder whose region is an elbow's bend (its halves' axes disagree) as "
                "fitted instead of refitting it as a torus or reporting it as an unclassified "
                "quadric (for comparisons)");
  cmd->add_flag("--refine-poses", options->refine_poses,
                "Several poses: register each view onto the first (point-to-plane ICP) before "
                "fusing, for poses known only approximately; prints each correction");
  cmd->add_flag("--no-cones", options->no_cones,
                "Do not try tapered cylinders as cones (reducers): every curved region's "
                "cylinder is kept as fitted (for comparisons)");
  cmd->add_flag("--merge-backoff", options->merge_backoff,
                "Undo the quadric merges of the regions whose cylinder was rejected (a tee's two "
                "pipes, a pipe and its post joined), try the parts again alone and in pairs; "
                "more pipes found, and more false cylinders (README)");
  cmd->add_flag("--strip-joins", options->strip_joins,
                "Try adjacent regions that the planar stage cut out of one thin pipe (strips a "
                "pixel or two thick, each a plane) as one cylinder; more pipes found, and more "
                "false cylinders and tori (README)");
  cmd->add_flag("--region-split", options->region_split,
                "Search the regions whose cylinder was rejected for a cylinder to split off (a "
                "pipe merged with its support post or its tee's branch; RANSAC over oriented "
                "point pairs); more pipes found, and more false cylinders (README)");
  cmd->add_flag("--plane-along-rays", options->plane_along_rays,
                "Judge each cylinder against the plane fitted along the rays (as the cylinder "
                "is) instead of the orthogonal least-squares plane; more pipes found, and more "
                "false cylinders (README)");
  cmd->add_flag("--corner-along-rays", options->corner_along_rays,
                "Also reject a cylinder that two planes meeting at a corner explain better along "
                "the rays (a square post seen nearly face-on); fewer false cylinders with "
                "--region-split, and thin pipes lost (README)");
  cmd->add_flag("--no-trimmed-refit", options->no_trimmed_refit,
                "Do not fit a cylinder rejected by its own tests again without the region's "
                "stray points (least trimmed squares: a post's strip merged into a pipe's "
                "region; on by default, README), for comparisons");
  cmd->add_flag("--trimmed-refit", options->trimmed_refit,
                "The trimmed refit (the default since session 13; kept for scripts that ask "
                "for it)");
  cmd->add_option("-o,--output", options->output, "World model JSON to write")->required();
  cmd->callback([options] { runModel(*options); });
}

}  // namespace

ARTISAN_REGISTER_COMMAND(30, addModelCommand);

}  // namespace artisan::cli
