#pragma once
/// @file
/// Which fitted cylinders (and planes) are one object, and merging the pieces one view split an
/// object into.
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
  /// mergeSplitCylinders only: a cylinder whose segment's middle lies inside another's volume
  /// (within its radius of its axis and within its extent, axes within max_axis_angle_rad)
  /// and that has fewer points is a piece of the other's surface whose radius its points did
  /// not fix, and joins it, when the radii are within this ratio (>= 0; below 1 turns it off).
  /// Two pipes cannot occupy one volume. The ratio keeps a true pipe in front of a large false
  /// "cylinder" (a wall and floor fitted as r 1.2 m) out of it. Measured (session 12, with
  /// --trimmed-refit): a tank's foot fitted as r 0.547 +- 0.029 m, 9 cm off the tank's axis
  /// (r 0.460 m); no such pair in the default chain's output over 23 scans.
  double max_nested_radius_ratio = 1.5;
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

/// Two planes of one view are one surface (a wall that a pipe in front of it cuts in two, a
/// floor on both sides of a tank) when all of these hold. The planar stage never compares them:
/// region growing merges adjacent regions only, and what stands in front keeps them apart.
struct PlaneAssociationParams {
  /// Normals within this angle (both face the sensor). (0, pi/2].
  double max_normal_angle_rad = 5.0 * std::numbers::pi / 180.0;
  /// The plane through both pieces' points raises the least-squares error of the two pieces'
  /// own planes by at most this many sigma^2: the planar stage's merge test
  /// (PlanarSegmentationParams::merge_threshold_sigma2, the same units and correlated-error
  /// allowance), which two patches of one plane pass at about 3 sigma^2. > 0. Default 16.
  double max_error_increase_sigma2 = 16.0;
  /// ... or by at most this many sigma^2 per point of the smaller piece (its points' mean
  /// square distance to the joined plane, above their own plane's): the pieces agree within
  /// the noise in practice where the statistical test above, with thousands of points, sees a
  /// millimetre's systematic difference (measured on the testbed at the paper's noise: a wall's
  /// pieces 1.4 mm apart, E_T 187 sigma^2 over 2242 points). Default 0.25: (0.5 sigma)^2, so a
  /// panel 2 cm in front of the wall at 1.5 cm noise (1.8 per point) stays apart. >= 0.
  double max_mean_square_increase_sigma2 = 0.25;
  /// ... and the view hides what lies between them: of the pixels (of neither piece) whose rays
  /// meet the joined plane inside the convex hull of both pieces' points, at most this fraction
  /// measure a range beyond it by more than 3 sigma, as they would through a gap between two
  /// separate surfaces. Pixels nearer (whatever stands in front) or on it are consistent with
  /// it; pixels without a return are not counted. [0, 1).
  double max_see_through_fraction = 0.05;
  /// Rays meeting the plane at a cosine of incidence below this are not counted (near grazing
  /// the hit range is hypersensitive to the fitted plane). [0, 1).
  double min_incidence_cos = 0.2;
};

/// Throws artisan::Error when a parameter is out of range, naming it and its value.
void validate(const PlaneAssociationParams& params);

/// One merge of mergeCoplanarPlanes.
struct CoplanarPlaneMerge {
  std::string kept_id;                    ///< the id the merged plane has now
  std::vector<std::string> absorbed_ids;  ///< the pieces' ids before the merge (kept first)
  std::size_t gap_rays = 0;               ///< rays between the pieces that were judged
  std::size_t see_through_rays = 0;       ///< ... of which measured beyond the plane
};

/// Merges the planes of one view that are one surface by the tests of PlaneAssociationParams,
/// greedily, the smallest error increase first (a group's moments and hull are its members'
/// union; each piece's moments are those of its region's pixels within 3 vertex sigmas of its
/// plane): each group becomes its largest member, refit (least squares, as extraction fits a
/// plane) on all its points, its outline their convex hull; the other members are removed and
/// their regions' pixels in `quadric_labels` relabelled to the kept member's region. Planes are
/// renumbered pl-1..n in order. Other primitives are left alone. `mesh` is the view the
/// primitives were extracted from. Throws artisan::Error on invalid params or labels that do
/// not match the mesh.
std::vector<CoplanarPlaneMerge> mergeCoplanarPlanes(std::vector<Primitive>& primitives,
                                                    std::vector<int>& quadric_labels,
                                                    const GridMesh& mesh,
                                                    const PlaneAssociationParams& params = {});

/// The pixels segmentation cut off a plane (strips along its edges, patches between the pipes
/// in front of it, a few pixels merged into a neighbouring region) that lie on it are given
/// back to it (absorbPlaneFragments).
struct FragmentParams {
  /// A pixel lies on the plane within this many vertex sigmas (GridMesh::vertex_sigma_m at the
  /// pixel's noise). > 0. Default 3.
  double gate_vertex_sigma = 3.0;
  /// A plane or unclassified quadric left with less than this fraction of its region's pixels
  /// is removed (its remaining pixels keep their label, explained by no primitive). [0, 1].
  double min_remaining_fraction = 0.5;
};

/// Throws artisan::Error when a parameter is out of range, naming it and its value.
void validate(const FragmentParams& params);

/// The pixels one plane took from one region in absorbPlaneFragments.
struct FragmentAbsorption {
  std::string plane_id;      ///< the plane that took them
  int region = -1;           ///< the region they came from (quadric label)
  std::string primitive_id;  ///< that region's primitive when it was removed; "" otherwise
  std::size_t pixels = 0;
};

/// Each plane of `primitives` (largest region first) grows from its region through the mesh's
/// links into the pixels that lie on it (FragmentParams::gate_vertex_sigma): pixels of regions
/// without a primitive or of unclassified quadrics, and of other planes where they do not lie
/// on their own; never pixels of cylinders, cones, spheres, boxes or tori. Its fit is
/// kept; its point count grows by the pixels taken and its outline becomes the hull of its
/// outline and theirs. A plane or quadric left with under min_remaining_fraction of its pixels
/// is removed, others lose the count. Planes are not renumbered. Throws artisan::Error on
/// invalid params or labels that do not match the mesh.
std::vector<FragmentAbsorption> absorbPlaneFragments(std::vector<Primitive>& primitives,
                                                     std::vector<int>& quadric_labels,
                                                     const GridMesh& mesh,
                                                     const FragmentParams& params = {});

}  // namespace artisan::modeling
