#pragma once
/// @file
/// Scoring a reconstructed world model against a ground-truth scene (`artisan eval`): each true
/// cylinder (pipes, tanks, any capped or open cylinder) is matched to at most one reconstructed
/// cylinder, and the radius error, axis angle error and axis offset are reported.
///
/// Matching rule (greedy, best offset first): a reconstructed cylinder matches a true one when
/// their axes are within `max_axis_angle_rad` and the reconstructed axis, at the middle of its
/// extent, lies within max(`max_axis_offset_m`, `max_axis_offset_radius_fraction` * r_true) of
/// the true axis line, and the middle lies within the true cylinder's length (plus that same
/// tolerance). Reconstructed cylinders that match nothing are false cylinders. Spheres and boxes
/// are matched by centre distance to true spheres and boxes (EvaluationParams). Cones
/// (scenes::Cone, reducers) are matched to reconstructed cones by the cylinders' rule, with the
/// true cone's larger radius in the offset tolerance; what matches nothing is a false cone.

#include <string>
#include <vector>

#include "artisan/scenes/scene.h"
#include "artisan/twin/world_model.h"

namespace artisan::twin {

struct EvaluationParams {
  double max_axis_angle_rad = 10.0 * 3.14159265358979323846 / 180.0;  ///< (0, pi/2]
  double max_axis_offset_m = 0.05;                                    ///< > 0
  double max_axis_offset_radius_fraction = 0.5;                       ///< >= 0
  /// A true cylinder counts as visible when at least this many pixels of the label image hit
  /// it (only used when pixel counts are given).
  int min_visible_pixels = 30;
  /// A visible true cylinder also counts as measurable when at least this many of its pixels
  /// are interior (LabelPixelCounts::interior; only used when interior counts are given). A
  /// pipe only a pixel or two across is all silhouette: each of its returns mixes it with what
  /// lies behind (a 1/2" pipe at 6 m in IODOX: 26 labelled pixels, every return 0.35-1.4 m
  /// off its axis), so no model could recover it from that scan.
  int min_interior_pixels = 30;
  /// A reconstructed sphere or box matches a true one (scenes::Sphere, scenes::Box) of the
  /// same kind when their centres are within max(max_center_offset_m,
  /// max_center_offset_size_fraction * r_true or the true box's smallest half size). Greedy,
  /// nearest first; what matches nothing is a false sphere or box.
  double max_center_offset_m = 0.1;              ///< > 0
  double max_center_offset_size_fraction = 0.5;  ///< >= 0
};

/// One true sphere (kind "sphere") or box ("box") and what matched it.
struct ShapeMatch {
  int truth_object = -1;
  std::string truth_name;
  scenes::Role role = scenes::Role::kOther;
  /// Sphere: (r, r, r) true radius. Box: the true full edge lengths along its x_O, y_O, z_O.
  Eigen::Vector3d true_size_m = Eigen::Vector3d::Zero();
  int visible_pixels = -1;
  bool visible = true;
  int primitive = -1;  ///< index into world.primitives, -1 when not found
  std::string primitive_id;
  double center_offset_m = 0.0;  ///< distance between the centres
  /// Recovered - true. Sphere: radius (all three the same). Box: along each true axis, the
  /// recovered edge most parallel to it minus the true edge.
  Eigen::Vector3d size_error_m = Eigen::Vector3d::Zero();
  double max_abs_size_error_m = 0.0;
};

/// One true torus segment (scenes::TorusSegment: elbows, and hand wheels as full tori) and
/// what matched it: a reconstructed torus segment whose centre line's middle point lies within
/// max(max_center_offset_m, max_center_offset_size_fraction * true major radius) of the true
/// one's (greedy, nearest first); what matches nothing is a false torus.
struct TorusMatch {
  int truth_object = -1;
  std::string truth_name;
  scenes::Role role = scenes::Role::kOther;
  double true_major_radius_m = 0.0;
  double true_minor_radius_m = 0.0;
  double true_sweep_rad = 0.0;
  int visible_pixels = -1;
  bool visible = true;
  int primitive = -1;  ///< index into world.primitives, -1 when not found
  std::string primitive_id;
  double midpoint_offset_m = 0.0;     ///< between the centre lines' middle points
  double center_offset_m = 0.0;       ///< between the bend centres (the frames' origins)
  double minor_radius_error_m = 0.0;  ///< recovered - true
  double major_radius_error_m = 0.0;
  double sweep_error_rad = 0.0;
};

struct CylinderMatch {
  int truth_object = -1;  ///< index into scene.objects
  std::string truth_name;
  scenes::Role role = scenes::Role::kOther;
  double true_radius_m = 0.0;
  int visible_pixels = -1;  ///< -1 when unknown
  bool visible = true;
  int interior_pixels = -1;  ///< -1 when unknown (LabelPixelCounts::interior)
  /// visible, and interior_pixels >= min_interior_pixels (= visible without interior counts)
  bool measurable = true;
  int primitive = -1;  ///< index into world.primitives, -1 when not found
  std::string primitive_id;
  double radius_m = 0.0;
  double radius_quadric_m = 0.0;
  double radius_error_m = 0.0;  ///< recovered - true
  double axis_angle_error_rad = 0.0;
  double axis_offset_m = 0.0;
};

/// One true cone frustum and what matched it.
struct ConeMatch {
  int truth_object = -1;  ///< index into scene.objects
  std::string truth_name;
  scenes::Role role = scenes::Role::kOther;
  double true_radius_bottom_m = 0.0;  ///< at z_O = -length/2
  double true_radius_top_m = 0.0;     ///< at z_O = +length/2
  double true_length_m = 0.0;
  int visible_pixels = -1;  ///< -1 when unknown
  bool visible = true;
  int primitive = -1;  ///< index into world.primitives, -1 when not found
  std::string primitive_id;
  /// Recovered - true radius at the true bottom and top end planes: the recovered cone's
  /// radius (linear along its axis) where the true end centres project onto its axis.
  double radius_bottom_error_m = 0.0;
  double radius_top_error_m = 0.0;
  double axis_angle_error_rad = 0.0;
  double axis_offset_m = 0.0;  ///< of the recovered mid-extent point from the true axis line
};

struct EvaluationReport {
  std::vector<CylinderMatch> cylinders;  ///< one per true cylinder
  std::vector<int> false_cylinders;      ///< indices into world.primitives
  int true_cylinders_visible = 0;
  int true_cylinders_found = 0;  ///< among the visible ones
  /// Among the visible ones, the measurable ones (CylinderMatch::measurable) and how many of
  /// them were found; equal to the visible counts without interior pixel counts.
  int true_cylinders_measurable = 0;
  int true_cylinders_measurable_found = 0;
  std::vector<ShapeMatch> spheres;  ///< one per true sphere
  std::vector<ShapeMatch> boxes;    ///< one per true box
  std::vector<int> false_spheres;   ///< indices into world.primitives
  std::vector<int> false_boxes;
  int true_spheres_visible = 0, true_spheres_found = 0;
  int true_boxes_visible = 0, true_boxes_found = 0;
  std::vector<TorusMatch> tori;  ///< one per true torus segment
  std::vector<int> false_tori;   ///< indices into world.primitives
  int true_tori_visible = 0, true_tori_found = 0;
  std::vector<ConeMatch> cones;  ///< one per true cone
  std::vector<int> false_cones;  ///< indices into world.primitives
  int true_cones_visible = 0, true_cones_found = 0;
};

/// `visible_pixels_per_object`, when non-empty, has one count per scene object (how many
/// pixels of the scan's label image hit it) and decides which true cylinders are visible.
/// The report also scores spheres and boxes (ShapeMatch) and torus segments (TorusMatch), same
/// visibility rule.
EvaluationReport evaluateCylinders(const WorldModel& world, const scenes::Scene& truth,
                                   const std::vector<int>& visible_pixels_per_object = {},
                                   const EvaluationParams& params = {});

/// Pixels of a scan's label image per scene object: `labelled`, every pixel that hits it, and
/// `interior`, those whose eight neighbours all hit it too. An interior pixel is away from
/// every silhouette, so its return measures the object alone: a simulated beam mixes two
/// surfaces only where a neighbouring pixel's centre ray hits another (sensorsim's mixed
/// pixels), and a real one's footprint spills over an edge the same way.
struct LabelPixelCounts {
  std::vector<int> labelled;
  std::vector<int> interior;
};

/// `labels` row-major, width * height, -1 where no object; labels >= n_objects are an error.
LabelPixelCounts countLabelPixels(const std::vector<int>& labels, int width, int height,
                                  std::size_t n_objects);

/// evaluateCylinders with `pixels.labelled` as the visible pixel counts, and each visible true
/// cylinder also judged measurable (EvaluationParams::min_interior_pixels).
EvaluationReport evaluateCylinders(const WorldModel& world, const scenes::Scene& truth,
                                   const LabelPixelCounts& pixels,
                                   const EvaluationParams& params = {});

/// Segmentation scores of Hoover et al., "An experimental comparison of range image
/// segmentation algorithms", IEEE PAMI 18(7), 1996, at tolerance T (0.5 < T <= 1).
///
/// Both label images have one entry per pixel, -1 where a pixel has no label. Truth regions
/// smaller than `min_truth_region_pixels` are left out of the counts (and their pixels out of
/// every overlap), as Hoover's ground truth leaves out tiny regions. A region takes part in at
/// most one classification, in the order: correct detection, over-segmentation,
/// under-segmentation; what remains is missed (truth) or noise (machine).
struct HooverParams {
  double tolerance = 0.8;
  int min_truth_region_pixels = 50;
};

struct HooverResult {
  int truth_regions = 0;
  int machine_regions = 0;
  int correct = 0;
  int over_segmented = 0;   ///< truth regions split into several machine regions
  int under_segmented = 0;  ///< machine regions that merge several truth regions
  int missed = 0;           ///< truth regions
  int noise = 0;            ///< machine regions
  [[nodiscard]] double correctRate() const {
    return truth_regions > 0 ? static_cast<double>(correct) / truth_regions : 0.0;
  }
};

HooverResult hooverMetrics(const std::vector<int>& truth_labels,
                           const std::vector<int>& machine_labels, const HooverParams& params = {});

}  // namespace artisan::twin
