#pragma once
/// @file
/// Boxes from planar faces (issue 6: control boxes, tanks' skids). After extraction, groups of
/// 2 or 3 plane primitives with mutually perpendicular normals, each small (a box's face, not a
/// wall or the floor), whose outlines meet along shared edges on the convex side (each face
/// lies behind the other's plane and reaches it) become one BoxPrimitive spanning their
/// outlines. Two faces see all three dimensions: the depth along each face's normal is the
/// other face's extent along it, the length along their common edge both faces' extent. A
/// single visible face makes no box (its depth is unseen). Faces are plane primitives and, given
/// the mesh, unclassified quadric regions that a trimmed plane fit explains.
///
/// The box replaces its faces in the model (a user wants one control box, not three loose
/// slabs); their ids and regions are kept in BoxPrimitive::face_ids and face_regions.

#include <cstddef>
#include <string>
#include <vector>

#include "artisan/modeling/mesh.h"
#include "artisan/modeling/primitive.h"

namespace artisan::modeling {

struct BoxParams {
  bool enabled = true;
  /// Faces' normals must be perpendicular within this, radians. Range (0, 0.5].
  double max_perpendicular_error_rad = 5.0 * 3.14159265358979323846 / 180.0;
  /// A face's outline longer than this (its largest extent) is a wall or floor, metres. > 0.
  double max_face_size_m = 1.5;
  std::size_t min_face_points = 30;  ///< planes with fewer points are no faces
  /// Outlines meet along an edge when each reaches the other's plane within
  /// max_edge_gap_m + edge_gap_sigmas * sigma (segmentation loses a pixel or two at a crease).
  double max_edge_gap_m = 0.06;  ///< >= 0
  double edge_gap_sigmas = 4.0;  ///< >= 0
  /// ... and their extents along the common edge overlap by this fraction of the shorter. (0,1]
  double min_edge_overlap = 0.5;
  /// With the mesh (the reconstruct() overload), an unclassified quadric region is a face too
  /// when a plane explains it after trimming: at least min_inlier_fraction of its points
  /// within 3 vertex sigmas of the plane, their RMS within max_face_rms_sigma vertex sigmas.
  /// (Smoothing bends a small face near its edges and mixed pixels at its silhouette add
  /// stray points: extraction then reports it as a quadric.) Ranges (0, 1] and > 0.
  double min_inlier_fraction = 0.85;
  double max_face_rms_sigma = 2.0;
};

/// What findBoxes did.
struct BoxReport {
  std::size_t boxes = 0;
  std::size_t faces_replaced = 0;
};

/// Replaces each group of box faces among `primitives` by a BoxPrimitive ("box-1", ...,
/// appended after the remaining primitives, in the order found). `sigma_m` is the range noise
/// (> 0) the edge gap scales with. Throws artisan::Error on invalid params.
BoxReport findBoxes(std::vector<Primitive>& primitives, const BoxParams& params, double sigma_m);

/// The same with the mesh and the quadric region labels (one per mesh vertex, -1 = none) the
/// primitives came from: unclassified quadric regions that are planar after trimming are faces
/// too (BoxParams::min_inlier_fraction); their outlines are the convex hull of the inliers.
/// sigma is mesh.sigma_m. A box made of them replaces them like plane faces.
BoxReport findBoxes(std::vector<Primitive>& primitives, const GridMesh& mesh,
                    const std::vector<int>& quadric_labels, const BoxParams& params);

}  // namespace artisan::modeling
