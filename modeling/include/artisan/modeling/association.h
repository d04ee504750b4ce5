#pragma once
/// @file
/// Which fitted cylinders are one object, and merging the pieces one view split an object into.
/// Segmentation cuts a pipe or a tank into several regions where something stands in front of
/// it (a pipe across a tank, a support across a pipe) or where a nozzle breaks its surface; each
/// region then gives its own cylinder, with the same axis and radius. Multi-view fusion
/// (modeling/fusion.h) associates cylinders by the same test across and within views; one view
/// merges its own pieces with mergeSplitCylinders, before the support refinement refits each
/// cylinder on the pixels its model explains.

#include <cstddef>
#include <numbers>
#include <string>
#include <vector>

#include "artisan/modeling/mesh.h"
#include "artisan/modeling/primitive.h"

namespace artisan::modeling {

/// Two cylinders are one when all of these hold.
struct CylinderAssociationParams {
  double max_axis_angle_rad = 10.0 * std::numbers::pi / 180.0;  ///< axes within, (0, pi/2]
  /// Each segment's middle within max(max_axis_distance_m, max_axis_distance_radius_fraction *
  /// the larger radius) of the other's axis line. > 0 and >= 0.
  double max_axis_distance_m = 0.04;
  double max_axis_distance_radius_fraction = 0.5;
  double max_radius_difference_m = 0.03;  ///< > 0
  /// The axial segments overlap or are at most this far apart, metres (>= 0). Default 0.3 m:
  /// the width of what commonly stands in front (a support, a pipe, a valve body).
  double max_extent_gap_m = 0.3;
  /// One view's pieces farther apart than that, up to this (metres, >= 0; 0 turns the test
  /// off), are still one object when the view shows the gap hidden, not empty: of the pixels
  /// whose rays meet the joined cylinder within the gap, at least min_gap_rays exist and at
  /// most max_see_through_fraction measure a range beyond it by more than 3 sigma (a pipe
  /// there would have stopped the ray). Pixels nearer than the cylinder (whatever stands in
  /// front) and on it are consistent with it. Only mergeSplitCylinders with a mesh applies it;
  /// multi-view fusion keeps the fixed gap. Measured on testbed seed 3 at the paper's noise:
  /// pipe C came out as two cylinders 1.34 m apart, the gap hidden behind pipe B and region F.
  double max_occluded_gap_m = 3.0;
  double max_see_through_fraction = 0.05;  ///< [0, 1)
  std::size_t min_gap_rays = 10;           ///< >= 1
};

/// Throws artisan::Error when a parameter is out of range, naming it and its value.
void validate(const CylinderAssociationParams& params);

/// Whether a and b are one cylinder by the tests of CylinderAssociationParams.
bool sameCylinder(const CylinderPrimitive& a, const CylinderPrimitive& b,
                  const CylinderAssociationParams& params);

/// One merge of mergeSplitCylinders.
struct SplitCylinderMerge {
  std::string kept_id;  ///< the id the merged cylinder has now
  /// The pieces' ids when they were merged (kept first): extraction's ids, or after the support
  /// refinement the ids of the first merge's output.
  std::vector<std::string> absorbed_ids;
};

/// Merges the cylinders of one view that sameCylinder associates (transitively): each group
/// becomes its best-supported member with the group's point count, its point-weighted mean
/// radius and the union of the members' extents on its axis; the other members are removed,
/// and their regions' pixels in `quadric_labels` are relabelled to the kept member's region, so
/// that the merged cylinder's region is the union. Cylinders are renumbered cyl-1..n in order.
/// The merged cylinder's fit RMS and sigmas are the kept member's until a refit (the support
/// refinement) replaces them. When `new_index` is given it receives, per primitive before the
/// merge, its index after it (an absorbed piece: the index of the cylinder it joined). Throws
/// artisan::Error on invalid params.
/// With `mesh` (the view the primitives were extracted from), coaxial pieces whose gap is
/// wider than max_extent_gap_m are joined when that gap is hidden (max_occluded_gap_m). Pieces
/// with a sphere, box or cone on their axis in the gap (a valve body, a reducer: an inline
/// component, centre within the larger of its half size and the pipe radius of the axis) are
/// two pipes, not one (connectivity.h joins them through it).
std::vector<SplitCylinderMerge> mergeSplitCylinders(std::vector<Primitive>& primitives,
                                                    std::vector<int>& quadric_labels,
                                                    const CylinderAssociationParams& params = {},
                                                    std::vector<std::size_t>* new_index = nullptr,
                                                    const GridMesh* mesh = nullptr);

}  // namespace artisan::modeling
