/// `artisan eval world.json --truth SCENE`: scores a reconstruction against the ground truth.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "artisan/common/error.h"
#include "artisan/common/pgm.h"
#include "artisan/scenes/geometry.h"
#include "artisan/scenes/scene_file.h"
#include "artisan/twin/evaluation.h"
#include "artisan/twin/world_model.h"
#include "command.h"

namespace artisan::cli {
namespace {

using nlohmann::json;

struct EvalOptions {
  std::string world;
  std::string truth;
  std::string labels;          ///< the scan's ground-truth label image (artisan scan: *-label.pgm)
  std::string segmentation;    ///< the model's region image (artisan model --segmentation)
  std::string surface_labels;  ///< the scan's surface labels (artisan scan: *-surface.pgm)
  double hoover_tolerance = 0.8;
  int min_region_pixels = 50;
  bool json_output = false;
};

/// Label image values are index + 1 with 0 = none; returns index or -1 per pixel.
std::vector<int> readLabels(const std::string& path, int* width, int* height) {
  const Pgm16 pgm = readPgm(path);
  std::vector<int> labels(pgm.values.size());
  for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = static_cast<int>(pgm.values[i]) - 1;
  *width = pgm.width;
  *height = pgm.height;
  return labels;
}

void runEval(const EvalOptions& o) {
  const twin::WorldModel world = twin::loadWorld(o.world);
  const scenes::Scene scene = scenes::loadScene(scenes::resolveScene(o.truth, sourceDir()));
  std::vector<int> truth_labels;
  twin::LabelPixelCounts pixels;
  int width = 0, height = 0;
  if (!o.labels.empty()) {
    truth_labels = readLabels(o.labels, &width, &height);
    for (int label : truth_labels) {
      ARTISAN_THROW_UNLESS(label < static_cast<int>(scene.objects.size()), o.labels, ": label ",
                           label + 1, " names no object of scene '", scene.name, "' (",
                           scene.objects.size(), " objects): wrong scene?");
    }
    pixels = twin::countLabelPixels(truth_labels, width, height, scene.objects.size());
  }
  const std::vector<int>& visible = pixels.labelled;
  const twin::EvaluationReport report = twin::evaluateCylinders(world, scene, pixels);
  json out;
  json rows = json::array();
  for (const auto& m : report.cylinders) {
    json row = {{"object", m.truth_name},
                {"role", scenes::toString(m.role)},
                {"true_radius_m", m.true_radius_m},
                {"visible", m.visible},
                {"visible_pixels", m.visible_pixels},
                {"interior_pixels", m.interior_pixels},
                {"measurable", m.measurable},
                {"found", m.primitive >= 0}};
    if (m.primitive >= 0) {
      row["primitive"] = m.primitive_id;
      row["radius_m"] = m.radius_m;
      row["radius_quadric_m"] =
          std::isfinite(m.radius_quadric_m) ? json(m.radius_quadric_m) : json();
      row["radius_error_m"] = m.radius_error_m;
      row["axis_angle_error_deg"] = m.axis_angle_error_rad * 180 / M_PI;
      row["axis_offset_m"] = m.axis_offset_m;
    }
    rows.push_back(row);
  }
  out["cylinders"] = rows;
  out["cylinders_visible"] = report.true_cylinders_visible;
  out["cylinders_found"] = report.true_cylinders_found;
  out["cylinders_measurable"] = report.true_cylinders_measurable;
  out["cylinders_measurable_found"] = report.true_cylinders_measurable_found;
  json false_ids = json::array();
  for (int i : report.false_cylinders) false_ids.push_back(world.primitives[i].primitive.id);
  out["false_cylinders"] = false_ids;
  // Spheres and boxes, the same way.
  for (const bool boxes : {false, true}) {
    const auto& matches = boxes ? report.boxes : report.spheres;
    json shape_rows = json::array();
    for (const auto& m : matches) {
      json row = {{"object", m.truth_name},
                  {"visible", m.visible},
                  {"visible_pixels", m.visible_pixels},
                  {"found", m.primitive >= 0}};
      if (boxes) {
        row["true_size_m"] = {m.true_size_m.x(), m.true_size_m.y(), m.true_size_m.z()};
      } else {
        row["true_radius_m"] = m.true_size_m.x();
      }
      if (m.primitive >= 0) {
        row["primitive"] = m.primitive_id;
        row["center_offset_m"] = m.center_offset_m;
        if (boxes) {
          row["size_error_m"] = {m.size_error_m.x(), m.size_error_m.y(), m.size_error_m.z()};
        } else {
          row["radius_error_m"] = m.size_error_m.x();
        }
      }
      shape_rows.push_back(row);
    }
    const std::string kind = boxes ? "boxes" : "spheres";
    out[kind] = shape_rows;
    out[kind + "_visible"] = boxes ? report.true_boxes_visible : report.true_spheres_visible;
    out[kind + "_found"] = boxes ? report.true_boxes_found : report.true_spheres_found;
    json false_shape_ids = json::array();
    for (int i : boxes ? report.false_boxes : report.false_spheres)
      false_shape_ids.push_back(world.primitives[i].primitive.id);
    out["false_" + kind] = false_shape_ids;
  }
  // Torus segments (elbows).
  {
    json rows = json::array();
    for (const auto& m : report.tori) {
      json row = {{"object", m.truth_name},
                  {"visible", m.visible},
                  {"visible_pixels", m.visible_pixels},
                  {"found", m.primitive >= 0},
                  {"true_major_radius_m", m.true_major_radius_m},
                  {"true_minor_radius_m", m.true_minor_radius_m},
                  {"true_sweep_rad", m.true_sweep_rad}};
      if (m.primitive >= 0) {
        row["primitive"] = m.primitive_id;
        row["midpoint_offset_m"] = m.midpoint_offset_m;
        row["center_offset_m"] = m.center_offset_m;
        row["minor_radius_error_m"] = m.minor_radius_error_m;
        row["major_radius_error_m"] = m.major_radius_error_m;
        row["sweep_error_rad"] = m.sweep_error_rad;
      }
      rows.push_back(row);
    }
    out["tori"] = rows;
    out["tori_visible"] = report.true_tori_visible;
    out["tori_found"] = report.true_tori_found;
    json false_ids_t = json::array();
    for (int i : report.false_tori) false_ids_t.push_back(world.primitives[i].primitive.id);
    out["false_tori"] = false_ids_t;
  }
  // Cones (reducers): radius errors at both true ends, axis angle and offset.
  {
    json cone_rows = json::array();
    for (const auto& m : report.cones) {
      json row = {{"object", m.truth_name},
                  {"visible", m.visible},
                  {"visible_pixels", m.visible_pixels},
                  {"found", m.primitive >= 0},
                  {"true_radius_bottom_m", m.true_radius_bottom_m},
                  {"true_radius_top_m", m.true_radius_top_m},
                  {"true_length_m", m.true_length_m}};
      if (m.primitive >= 0) {
        row["primitive"] = m.primitive_id;
        row["radius_bottom_error_m"] = m.radius_bottom_error_m;
        row["radius_top_error_m"] = m.radius_top_error_m;
        row["axis_angle_error_deg"] = m.axis_angle_error_rad * 180 / M_PI;
        row["axis_offset_m"] = m.axis_offset_m;
      }
      cone_rows.push_back(row);
    }
    out["cones"] = cone_rows;
    out["cones_visible"] = report.true_cones_visible;
    out["cones_found"] = report.true_cones_found;
    json false_cone_ids = json::array();
    for (int i : report.false_cones) false_cone_ids.push_back(world.primitives[i].primitive.id);
    out["false_cones"] = false_cone_ids;
  }

  if (!o.json_output) {
    // "pixels": how many pixels of the label image the object covers (- without one): a
    // pipe a few pixels across cannot be told from a plane, whatever the algorithm.
    // "interior": of those, the pixels all of whose neighbours hit the object too (returns
    // that measure it alone; twin::LabelPixelCounts).
    std::printf("%-24s %-8s %8s %7s %8s %8s %9s %9s %9s %9s\n", "object", "role", "true cm",
                "pixels", "interior", "found", "radius cm", "err mm", "axis deg", "off mm");
    for (const auto& m : report.cylinders) {
      if (!m.visible) continue;
      const std::string pixels = m.visible_pixels >= 0 ? std::to_string(m.visible_pixels) : "-";
      const std::string interior = m.interior_pixels >= 0 ? std::to_string(m.interior_pixels) : "-";
      if (m.primitive >= 0) {
        std::printf("%-24s %-8s %8.2f %7s %8s %8s %9.2f %+9.1f %9.2f %9.1f\n", m.truth_name.c_str(),
                    scenes::toString(m.role).c_str(), 100 * m.true_radius_m, pixels.c_str(),
                    interior.c_str(), m.primitive_id.c_str(), 100 * m.radius_m,
                    1000 * m.radius_error_m, m.axis_angle_error_rad * 180 / M_PI,
                    1000 * m.axis_offset_m);
      } else {
        std::printf("%-24s %-8s %8.2f %7s %8s %8s\n", m.truth_name.c_str(),
                    scenes::toString(m.role).c_str(), 100 * m.true_radius_m, pixels.c_str(),
                    interior.c_str(), "missed");
      }
    }
    std::printf("cylinders: %d of %d %s found, %zu false\n", report.true_cylinders_found,
                report.true_cylinders_visible,
                visible.empty() ? "(all, no label image)" : "visible",
                report.false_cylinders.size());
    if (!visible.empty()) {
      std::printf("cylinders: %d of %d measurable (>= %d interior pixels) found\n",
                  report.true_cylinders_measurable_found, report.true_cylinders_measurable,
                  twin::EvaluationParams{}.min_interior_pixels);
    }
    for (const bool boxes : {false, true}) {
      const auto& matches = boxes ? report.boxes : report.spheres;
      for (const auto& m : matches) {
        if (!m.visible) continue;
        const std::string pixels = m.visible_pixels >= 0 ? std::to_string(m.visible_pixels) : "-";
        // Missed ones are only in --json: a cell has dozens of box-shaped grating bars.
        if (m.primitive < 0) continue;
        if (boxes) {
          std::printf(
              "%-24s %-8s %7s  %s  true %.3f x %.3f x %.3f m  size err %+.1f %+.1f %+.1f mm  "
              "centre off %.1f mm\n",
              m.truth_name.c_str(), "box", pixels.c_str(), m.primitive_id.c_str(),
              m.true_size_m.x(), m.true_size_m.y(), m.true_size_m.z(), 1000 * m.size_error_m.x(),
              1000 * m.size_error_m.y(), 1000 * m.size_error_m.z(), 1000 * m.center_offset_m);
        } else {
          std::printf(
              "%-24s %-8s %7s  %s  true r %.2f cm  radius err %+.1f mm  centre off %.1f mm\n",
              m.truth_name.c_str(), "sphere", pixels.c_str(), m.primitive_id.c_str(),
              100 * m.true_size_m.x(), 1000 * m.size_error_m.x(), 1000 * m.center_offset_m);
        }
      }
    }
    std::printf("spheres: %d of %d %s found, %zu false; boxes: %d of %d found, %zu false\n",
                report.true_spheres_found, report.true_spheres_visible,
                visible.empty() ? "(all, no label image)" : "visible", report.false_spheres.size(),
                report.true_boxes_found, report.true_boxes_visible, report.false_boxes.size());
    for (const auto& m : report.tori) {
      if (!m.visible || m.primitive < 0) continue;
      const std::string pixels = m.visible_pixels >= 0 ? std::to_string(m.visible_pixels) : "-";
      std::printf(
          "%-24s %-8s %7s  %s  true r %.2f cm R %.3f m  minor err %+.1f mm  major err %+.1f mm  "
          "centre off %.1f mm\n",
          m.truth_name.c_str(), "torus", pixels.c_str(), m.primitive_id.c_str(),
          100 * m.true_minor_radius_m, m.true_major_radius_m, 1000 * m.minor_radius_error_m,
          1000 * m.major_radius_error_m, 1000 * m.center_offset_m);
    }
    std::printf("torus segments: %d of %d %s found, %zu false\n", report.true_tori_found,
                report.true_tori_visible, visible.empty() ? "(all, no label image)" : "visible",
                report.false_tori.size());
    for (const auto& m : report.cones) {
      if (!m.visible) continue;
      const std::string pixels = m.visible_pixels >= 0 ? std::to_string(m.visible_pixels) : "-";
      if (m.primitive < 0) {
        std::printf("%-24s %-8s %7s  missed\n", m.truth_name.c_str(), "cone", pixels.c_str());
        continue;
      }
      std::printf(
          "%-24s %-8s %7s  %s  true r %.2f -> %.2f cm  radius err %+.1f, %+.1f mm  axis %.2f deg  "
          "off %.1f mm\n",
          m.truth_name.c_str(), "cone", pixels.c_str(), m.primitive_id.c_str(),
          100 * m.true_radius_bottom_m, 100 * m.true_radius_top_m, 1000 * m.radius_bottom_error_m,
          1000 * m.radius_top_error_m, m.axis_angle_error_rad * 180 / M_PI, 1000 * m.axis_offset_m);
    }
    std::printf("cones: %d of %d %s found, %zu false\n", report.true_cones_found,
                report.true_cones_visible, visible.empty() ? "(all, no label image)" : "visible",
                report.false_cones.size());
  }

  if (!o.segmentation.empty()) {
    ARTISAN_THROW_UNLESS(!o.labels.empty(), "--segmentation needs --labels (the truth labels)");
    int seg_width = 0, seg_height = 0;
    const std::vector<int> machine = readLabels(o.segmentation, &seg_width, &seg_height);
    ARTISAN_THROW_UNLESS(seg_width == width && seg_height == height, o.segmentation, ": ",
                         seg_width, "x", seg_height, " does not match the labels' ", width, "x",
                         height);
    twin::HooverParams params;
    params.tolerance = o.hoover_tolerance;
    params.min_truth_region_pixels = o.min_region_pixels;
    const auto score = [&](const std::vector<int>& truth, const char* key, const char* what) {
      const twin::HooverResult h = twin::hooverMetrics(truth, machine, params);
      out[key] = {{"tolerance", params.tolerance},
                  {"truth_regions", h.truth_regions},
                  {"machine_regions", h.machine_regions},
                  {"correct", h.correct},
                  {"over_segmented", h.over_segmented},
                  {"under_segmented", h.under_segmented},
                  {"missed", h.missed},
                  {"noise", h.noise},
                  {"correct_rate", h.correctRate()}};
      if (!o.json_output) {
        std::printf(
            "segmentation against %s (Hoover, T=%.2f): %d truth regions, %d machine regions: "
            "%d correct (%.0f%%), %d over, %d under, %d missed, %d noise\n",
            what, params.tolerance, h.truth_regions, h.machine_regions, h.correct,
            100 * h.correctRate(), h.over_segmented, h.under_segmented, h.missed, h.noise);
      }
    };
    score(truth_labels, "hoover", "objects");
    if (!o.surface_labels.empty()) {
      int surface_width = 0, surface_height = 0;
      const std::vector<int> surfaces =
          readLabels(o.surface_labels, &surface_width, &surface_height);
      ARTISAN_THROW_UNLESS(surface_width == width && surface_height == height, o.surface_labels,
                           ": ", surface_width, "x", surface_height, " does not match the labels' ",
                           width, "x", height);
      // Each surface belongs to the object the label image names there.
      for (std::size_t i = 0; i < surfaces.size(); ++i) {
        const int object = surfaces[i] < 0 ? -1 : surfaces[i] / scenes::kMaxSurfacesPerShape;
        ARTISAN_THROW_UNLESS(object == truth_labels[i] || (surfaces[i] == 65534 && object >= 0),
                             o.surface_labels, ": pixel ", i, " has surface ", surfaces[i],
                             " of object ", object, " where ", o.labels, " has object ",
                             truth_labels[i]);
      }
      score(surfaces, "hoover_surfaces", "surfaces");
    }
  } else {
    ARTISAN_THROW_UNLESS(o.surface_labels.empty(),
                         "--surface-labels needs --segmentation (the model's regions to score)");
  }
  if (o.json_output) std::printf("%s\n", out.dump(2).c_str());
}

void addEvalCommand(CLI::App& app) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand("eval", "Score a world model against a ground-truth scene");
  cmd->add_option("world", o->world, "World model JSON")->required()->check(CLI::ExistingFile);
  cmd->add_option("--truth", o->truth, "Ground-truth scene: bundled name or scene file")
      ->required();
  cmd->add_option("--labels", o->labels,
                  "The scan's ground-truth label image (*-label.pgm from artisan scan): decides "
                  "which true cylinders are visible (30 pixels) and measurable (30 interior "
                  "pixels: all eight neighbours on the object)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--segmentation", o->segmentation,
                  "The model's region image (artisan model --segmentation): adds Hoover metrics")
      ->check(CLI::ExistingFile);
  cmd->add_option("--surface-labels", o->surface_labels,
                  "The scan's surface labels (*-surface.pgm from artisan scan): also scores the "
                  "segmentation against surfaces (each face of a box, a cylinder's side and "
                  "caps), as Hoover et al. label their ground truth")
      ->check(CLI::ExistingFile);
  cmd->add_option("--hoover-tolerance", o->hoover_tolerance, "Hoover tolerance T, (0.5, 1]")
      ->capture_default_str();
  cmd->add_option("--min-region", o->min_region_pixels,
                  "Truth regions smaller than this many pixels are not scored")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--json", o->json_output, "Print the results as JSON");
  cmd->callback([o] { runEval(*o); });
}

}  // namespace

ARTISAN_REGISTER_COMMAND(35, addEvalCommand);

}  // namespace artisan::cli
