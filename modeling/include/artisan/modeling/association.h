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
std::vector<SplitCylinderMerge> mergeSplitCylinders(std::vector<Primitive>& primitives,
                                                    std::vector<int>& quadric_labels,
                                                    const CylinderAssociationParams& params = {},
                                                    std::vector<std::size_t>* new_index = nullptr);

}  // namespace artisan::modeling
